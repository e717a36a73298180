#pragma once
// The host step of coupled_simulation.hpp (Fig. 6) is the fixed sequence of named stages in
// `host_step_stages`, each a free function of the state it reads (const) and writes:
//   dem_substeps   x(t0); the DEM substeps but the last, with the reactions extrapolated from
//                  the two previous FEM steps (grain_stages.cpp)
//   grain_drift    psy's last (sub)step begins (opening kick and drift): x(t1)
//   rod_solve      per rod group the grain-rod candidates, then giraffe's steps with the grains
//                  prescribed from x(t0) to x(t1): f_str, m_str at x(t1) (rod_solve.cpp)
//   grain_closing  psy's last (sub)step ends with them; they become the reaction at x(t0) of
//                  the next step
// The grain stages run where the case has a psy world, rod_solve where it has rod groups.
#include <array>

#include "coupling/coupled_setup.hpp"
#include "coupling/grain_loads.hpp"
#include "coupling/grain_side.hpp"
#include "coupling/host_ledger.hpp"
#include "coupling/rod_side.hpp"

namespace coupling {

enum class HostStage { dem_substeps, grain_drift, rod_solve, grain_closing };
inline constexpr std::array<HostStage, 4> host_step_stages = {
    HostStage::dem_substeps, HostStage::grain_drift, HostStage::rod_solve, HostStage::grain_closing};

// The host step under way [t0, t1], as every stage is told it.
struct HostStep {
  double t0 = 0.0, t1 = 0.0;  // [s]
  long number = 0;            // 1 for the run's first step
  bool with_grains = false;   // the case has grains (else the rods run alone)
  // /time/tolerance: as many DEM substeps as psy's steps fit in [t0, t1], the reactions
  // extrapolated over previous_h, the last host step kept [s] (0: none); else dem_substeps.
  bool adaptive = false;
  double previous_h = 0.0;
};

// dem_substeps: grains.x_start, then each substep with reactions.at_substep_end.
void take_dem_substeps(const HostStep& step, const CoupledSetup& setup, GrainSide& grains,
                       GrainRodReactions& reactions, CouplingStats& stats);
// grain_drift: grains.x_before, x_after, omega, rotation and x_end.
void drift_grains(const CoupledSetup& setup, GrainSide& grains, CouplingStats& stats);
// rod_solve: each group's candidates and step, f_str, m_str of its contacts into at_step_end.
void solve_rods(const HostStep& step, const CoupledSetup& setup, const GrainSide& grains, RodSide& rods,
                GrainLoads& at_step_end, CouplingStats& stats, WarningsGiven& warned);
// grain_closing: psy's step closed with reactions.at_step_end, which becomes at_step_start.
void close_grain_step(const HostStep& step, const CoupledSetup& setup, GrainSide& grains,
                      GrainRodReactions& reactions, CouplingStats& stats);

// A Model::step result into the counters (its notice on stderr unless quiet).
void count_rod_step(const giraffe::StepStatus& st, bool quiet, CouplingStats& stats);

}  // namespace coupling
