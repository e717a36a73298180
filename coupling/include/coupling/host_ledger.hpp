#pragma once
// What a coupled run has booked so far beside the solvers' own state (coupled_simulation.hpp):
// its clock, the counters and costs, and the warnings given once.
namespace coupling {

// Counters and wall-clock costs for benchmarks and tests (recorded as /stats/* series, see
// simulation_output.cpp). Seconds are wall time, summed from the start of the run.
struct CouplingStats {
  long group_solves = 0;     // Model::step calls (group-steps solved, catch-up steps included)
  long group_skips = 0;      // group-steps skipped (at rest, no grain nearby)
  long newton_iterations = 0;
  long factorizations = 0;   // numeric LU factorisations of the rod Newton matrices
  long rigid_steps = 0;      // rigid parts moved to their prescribed state (RodModel::rigid: no FEM solve)
  long candidate_pairs = 0;  // summed over steps
  long active_contacts = 0;  // grain-rod pairs in contact at the end of a step, summed
  long missed_contact_risk = 0;  // steps in which a node outran the search margin towards an unlisted grain
  long pass_through = 0;         // grains whose centre crossed a touching rod's axis (contact_watch.hpp)
  long deep_first_contact = 0;   // grain-rod pairs first seen deeper than the smaller radius
  long components_solved = 0;    // independent rod components solved inside the group solves
  long components_skipped = 0;   // components at rest and untouched (not solved)
  long cuts = 0;                 // step halvings in giraffe
  long full_newton_retries = 0;  // ReuseFactorization::automatic: failed modified solves redone with full Newton
  double first_contact_time = 0.0;  // [s] end of the first step with a grain-rod contact
  double step_seconds = 0.0;         // whole host steps (advance)
  double step_cpu_seconds = 0.0;     // their process CPU time (all threads, spin-waits included)
  double dem_seconds = 0.0;          // psy steps
  double broad_phase_seconds = 0.0;  // grain binning and grain-rod candidate queries
  double rod_seconds = 0.0;          // Model::step calls
  double rod_assembly_seconds = 0.0; // of which assembly (residual, tangent, coupling hook)
  double rod_linear_seconds = 0.0;   // of which LU factorisations and solves
};

// The warnings a run gives once (on stderr, unless quiet).
struct WarningsGiven {
  bool search_margin = false;  // a rod node outran the grain search margin
  bool pass_through = false;   // a grain's centre crossed the axis of a rod it touches
  bool deep_contact = false;   // a grain-rod contact first seen deeper than the smaller radius
  bool min_step = false;       // /time/tolerance: a step at /solver/min_dt kept above 2x the tolerance
};

struct HostLedger {
  double time = 0.0;  // [s]; in a static rod analysis the load factor
  long steps = 0;
  CouplingStats stats;
  WarningsGiven warned;
};

}  // namespace coupling
