#pragma once
// The DEM system of Sect. 2 advanced in time by velocity-Verlet (see integrator.hpp).
// A step is the fixed sequence of named stages in `step_stages`:
//   opening_kick   v += dt/2 f/m, omega += dt/2 m/j (loads of the previous step)
//   drift          x += dt v (and the largest displacement since the Verlet list's build);
//                  orientation composed with the increment dt omega if tracked
//   neighbours     rebuild the Verlet list if a particle moved more than skin/2 (the
//                  automatic skin is re-chosen first, see skin_reason)
//   body_loads     f = m g + f_str, m = m_str (Eq. 2-3)
//   pair_forces    per pair: near field (Eq. 5), Hertz normal (Eq. 7-11), friction (13-16 or
//                  stick-slip), added to both particles in ascending pair order (several
//                  threads: each owns a block of particles and adds in that same order,
//                  src/pair_blocks.hpp, so the sums do not depend on the thread count)
//   wall_loads     rigid walls (Eq. 12) with their prescribed motion
//   sleep          sleeping grains (psy/sleep.hpp): the wake rules, and at every rest check
//                  the islands at rest fall asleep; the other stages then run over the awake
//                  grains and the pairs with one at least (src/sleep_stage.cpp)
//   closing_kick   v += dt/2 f/m with the drag of Eq. (4) taken implicitly; then the energy
//                  ledger (see dissipated_energy) takes the power of this step's loads
// Every stage runs over an index range with OpenMP; no stage allocates once the lists are warm.
#include <array>
#include <cstdint>
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "psy/grain_states.hpp"
#include "psy/state_archive.hpp"
#include "psy/neighbor_list.hpp"
#include "psy/pair_properties.hpp"
#include "psy/particle_store.hpp"
#include "psy/scene_def.hpp"
#include "psy/scene_setup.hpp"
#include "psy/time_step.hpp"
#include "psy/walls.hpp"

namespace psy {

namespace detail {
struct ContactBatch;  // psy/src/contact_batch.hpp
struct PairBlocks;    // psy/src/pair_blocks.hpp
}

enum class Stage {
  opening_kick, drift, neighbours, body_loads, pair_forces, wall_loads, sleep, closing_kick
};
inline constexpr std::array<Stage, 8> step_stages = {
    Stage::opening_kick, Stage::drift,      Stage::neighbours, Stage::body_loads,
    Stage::pair_forces,  Stage::wall_loads, Stage::sleep,      Stage::closing_kick};
const char* stage_name(Stage s);

class World {
 public:
  // Runs resolve_scene(def) (generated particles, dt of Eq. 37 when def.dt <= 0), then as below.
  explicit World(const SceneDef& def);
  // Computes the loads at t = 0 of a resolved scene.
  explicit World(ResolvedScene scene);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  void step();  // advance by dt(): begin_step(), then finish_step() with the loads held
  // The step in two halves, for a host that needs the positions x_{n+1} before it can give the
  // loads f_str, m_str at them (Sect. 5). begin_step() runs opening_kick and drift: positions,
  // v_{n+1/2} and omega_{n+1/2} are then those of the step. finish_step(f, m) sets the loads as
  // set_external_loads does and runs the other stages; time() and steps() advance there.
  void begin_step();
  void finish_step(std::span<const Vec3> forces, std::span<const Vec3> moments);

  // Restart checkpoint (checkpoint.cpp): what the next step reads beyond the definition:
  // kinematics and loads, external loads, the Verlet list with its build positions, pair
  // states and histories, the wall candidates with theirs, the energy ledger, time, step count
  // and dt. restore_state expects a World built from the same definition (throws
  // std::invalid_argument on a mismatch); the next step() then gives the same bits as in the
  // saved run.
  void save_state(psy::StateArchive& out) const;
  void restore_state(const psy::StateArchive& in);

  // The seam of domain decomposition (psy/include/psy/domain/, grain_exchange.cpp); a serial
  // run never calls these. The world then holds a subset of the grains, in ascending global id
  // (so every grain's loads are summed in the serial order: partners by ascending id), some of
  // them ghosts: copies of another world's grains whose kinematics the caller sets each step.
  // export_grains: the state of every slot that is no ghost, in slot order.
  GrainStates export_grains() const;
  // Replaces the grains by `grains` (ascending id, ids of definition().particles), `ghost[k]`
  // != 0 for copies. Their listed pairs become the Verlet list (pairs to grains absent here
  // are dropped: they are out of reach) and their build positions its reference; loads,
  // ledger, clock and skin are kept, and the grains stay in id order. Requires the grains in
  // id order now (stable_ids() empty), no applied forces and sleeping grains off.
  void import_grains(const GrainStates& grains, std::vector<unsigned char> ghost);
  // Between begin_step() and finish_step(): the positions, v_{n+1/2} and omega_{n+1/2} of
  // `slots` (the ghosts, from their owners).
  void set_kinematics(std::span<const std::uint32_t> slots, std::span<const Vec3> x,
                      std::span<const Vec3> v, std::span<const Vec3> w);
  // Between begin_step() and finish_step(): the rebuild test of this step reads `d2` as the
  // largest squared displacement since the build (the largest over all worlds; infinity: rebuild).
  void set_rebuild_displacement(double d2) { max_displacement2_ = d2; }
  // finish_step with the external loads held (those of the last set_external_loads, or none).
  void finish_step();
  // A fixed Verlet skin from now on (the automatic one is chosen per world from its own counts).
  void fix_skin(double skin);
  // The automatic skin's choice for a build now, from this world's list and velocities
  // (skin_choice.hpp); a decomposition takes the largest over its worlds.
  double automatic_skin() const { return next_skin(); }
  LedgerState ledger() const { return {last_power_.nonelastic, last_power_.wall, dissipated_, wall_work_}; }
  void set_ledger(const LedgerState& s);
  // Per slot, 1 for a ghost (empty: none).
  std::span<const unsigned char> ghosts() const { return ghost_; }

  double time() const { return time_; }
  double dt() const { return dt_; }
  long steps() const { return steps_; }
  // The particles in id order: id i is the i-th particle of the definition (generated ones
  // after the listed ones), as the result file and set_external_loads see them. A copy: the
  // state now, which later steps leave as it is.
  ParticleStore particle_snapshot() const;
  // The same into `out`, whose storage it reuses (for a host that reads the grains every step).
  void snapshot_particles(ParticleStore& out) const;
  // One array of the snapshot into `out`, e.g. snapshot_field(&ParticleStore::position, x).
  template <class T>
  void snapshot_field(std::vector<T> ParticleStore::*field, std::vector<T>& out) const;
  // The particles as stored: slot k holds id stable_ids()[k] (slot k is id k while
  // stable_ids() is empty). For sums and scans that do not care about the order.
  const ParticleStore& particles_as_stored() const { return particles_; }
  std::span<const std::uint32_t> stable_ids() const { return stable_id_; }
  // The line saying whether and why the grains are kept along a space-filling curve, and
  // whether the pair loop prefetches their data.
  const std::string& spatial_order_reason() const { return spatial_order_reason_; }
  // The line saying which Verlet skin the neighbour list uses and why: the case's, or the
  // automatic one (psy/src/skin_choice.hpp), re-chosen at every rebuild.
  const std::string& skin_reason() const { return skin_reason_; }
  // One line on the neighbour list so far: its builds, one per how many steps, and the skins.
  std::string neighbor_summary() const;
  // The definition as run: generated particles are in its particle list, and dt is set.
  const SceneDef& definition() const { return def_; }
  // The line saying how dt was chosen (Eq. 37 pair and v_rel, or "given in the case").
  const std::string& dt_reason() const { return dt_reason_; }
  // No friction and no external moment so far: omega is constant, and its update is skipped.
  bool spin_free() const { return spin_free_; }
  // Sleeping grains: the thresholds with their reasons (reason empty-free: says "off" and why),
  // the grains asleep now (in id order: 1 asleep), and the grain-steps spent asleep so far.
  const SleepThresholds& sleep_thresholds() const { return sleep_; }
  std::size_t sleeping_grains() const { return sleepers_; }
  std::vector<unsigned char> asleep() const;
  double grain_steps_asleep() const { return grain_steps_asleep_; }
  std::string sleep_summary() const;  // one line for the run's cost report
  // v_rel of Eq. (37) for this scene (scene_setup.hpp).
  const ImpactSpeed& impact_speed() const { return impact_; }

  // f_str and m_str of Eq. (2-3): loads from neighbouring structures, one per particle,
  // held until replaced. One per particle, in id order.
  void set_external_loads(std::span<const Vec3> forces, std::span<const Vec3> moments);
  // Forces a user applies to the grains (a drag from their own field, a push), one per
  // particle in id order [N], added to f at body_loads of every later step and held until
  // replaced. The loads held now, which the next opening kick reads, take the change at once:
  // a force set between steps acts from time() on. Empty: none (a World never given any steps
  // as before, to the bit). Not between begin_step() and finish_step().
  void set_applied_forces(std::span<const Vec3> forces);
  // Work of the applied forces since t = 0 [J]: per step dt F . v_{n+1/2}, which is the change
  // of velocity-Verlet's kinetic energy that a force constant over the step makes, exactly.
  double applied_work() const { return applied_work_; }
  // The applied forces in id order (empty: none).
  std::vector<Vec3> applied_forces() const;

  // Sums of the state after each step, taken in the closing kick's pass over the grains (the
  // one that already reads v, omega, f, m), for a host's energy guard and health check that
  // would otherwise make their own passes every step. Off by default (the step as without).
  // The sums add over fixed chunks of 1024 grains (the same for any thread count), so they
  // equal kinetic_energy(), potential_energy() and verlet_shadow_term() to rounding (the order
  // of the additions; the kinetic energy also multiplies by j where kinetic_energy() divides
  // by 1/j).
  struct StepSums {
    double kinetic = 0.0;        // as kinetic_energy() [J]
    double potential = 0.0;      // as potential_energy() [J]
    double verlet_shadow = 0.0;  // as verlet_shadow_term(particle_snapshot(), dt()) [J]
    // Some grain may be unhealthy (see runaway_particle): |v| dt near or past its radius, or
    // a sum not finite (a non-finite position, velocity or load makes it so).
    bool suspect = false;
  };
  // on: the health flag after every step, the energies after the steps whose count (steps())
  // is a multiple of energies_every.
  void keep_step_sums(bool on, long energies_every = 1);
  // The sums of the state now; nothing when they are off, were not due at this step, or the
  // state changed since the step.
  std::optional<StepSums> step_sums() const;
  // psy::find_runaway_particle of the state now, with the grains' ids; from the step sums when
  // they are fresh and find nothing suspect (no pass over the grains), else a scan.
  std::optional<std::string> runaway_particle() const;

  double kinetic_energy() const;   // translational + rotational [J]
  double potential_energy() const; // gravity, relative to the origin [J]
  double contact_energy() const;   // elastic Hertz energy of all grain and wall contacts [J]
  Vec3 linear_momentum() const;    // sum m v [kg m/s]
  // Energy ledger of the grain-grain and grain-wall contacts since t = 0, so that
  //   kinetic + potential + contact + dissipated - wall_work  (+ work of f_str, m_str, drag)
  // stays at its initial value up to the integrator's error.
  //   dissipated_energy: minus the work of the non-elastic part of every contact load (normal
  //     dashpot of Eq. 10, friction force and its moment, Eq. 13-16), on the grains relative
  //     to the wall they touch. With the stick-slip law it also holds the energy stored in the
  //     tangential springs (k_t depends on the overlap, so that spring has no potential).
  //   wall_work: work of the moving walls on the grains, the integral of f_wall . v_wall.
  // Discretisation: velocity-Verlet's kicks change the kinetic energy by exactly
  // dt f_n . v_n over [t_n-1/2, t_n+1/2] (v_n the full-step velocity), so the load of step n
  // is booked as dt/2 f_n . v_n at its closing kick and again at the next opening kick.
  // Summed per particle in index order: the same to the bit for any thread count.
  // Not included: the near-field force of Eq. (5) (conservative, but no potential kept).
  double dissipated_energy() const { return dissipated_; }  // [J]
  double wall_work() const { return wall_work_; }            // [J]

  std::size_t pair_contacts() const;  // grain-grain pairs in contact now
  std::size_t wall_contacts() const;  // grain-wall contacts now
  const NeighborList& neighbors() const { return neighbors_; }
  std::span<const PlaneWall> walls() const { return walls_; }
  // Wall-clock seconds spent in each stage so far (all threads together count once).
  double stage_seconds(Stage s) const { return stage_seconds_[static_cast<int>(s)]; }

 private:
  // Material constants of a pair of materials (grain-grain) or of a material and a plane.
  struct PairMaterial {
    double modulus = 0.0, shear_modulus = 0.0, damping_ratio = 0.0, friction = 0.0;
  };
  void build_material_tables();
  void build_wall_candidates();
  // Spatial order (reorder.cpp): chosen in the constructor, applied at neighbour-list rebuilds.
  void choose_spatial_order();
  bool spatial_order_due();
  void stop_spatial_order();  // for good, once external loads are set
  void apply_spatial_order();
  // Puts the slots in the order `ids` of a checkpoint (empty: id order), static data included.
  void restore_slot_order(const std::vector<std::uint32_t>& ids);
  void run_stage(Stage s);
  // The Verlet list and the wall candidates around the current positions, with skin_.
  void rebuild_lists();
  // The automatic skin for the next build, from the current list's counts and the largest
  // displacement per step: over the list's life and at the current velocities.
  double next_skin() const;
  double max_velocity2() const;  // max |v|^2 over the grains [m^2/s^2]
  void finish_stages();  // neighbours to closing_kick, then the clock
  void compute_body_loads();
  void compute_pair_forces();
  void compute_wall_loads();
  // Pair stage in batches (see contact_batch.hpp): fill_pair_batch lists the interacting pairs
  // of [k, end) into b, at most a batch, and returns where it stopped. Halo: [k, end) are
  // positions in the halo list (pair_blocks.hpp); otherwise pairs, those with a second
  // particle at or beyond second_end left out (the halo's). The pairs' loads then go to the
  // particles (apply) or, for the halo, into its table (store_halo_batch).
  template <bool Halo>
  std::size_t fill_pair_batch(std::size_t k, std::size_t end, std::uint32_t second_end,
                              detail::ContactBatch& b);
  void evaluate_pair_batch(detail::ContactBatch& b);
  void pair_constants(detail::ContactBatch& b, int q, std::uint32_t i, std::uint32_t j) const;
  void wall_constants(detail::ContactBatch& b, int q, std::uint32_t i, std::uint32_t w) const;
  void prepare_batches();  // one pair and one wall batch per thread
  void apply_pair_batch(const detail::ContactBatch& b);
  void store_halo_batch(const detail::ContactBatch& b);
  void apply_halo_loads(int block);  // the halo's loads on the particles of block, before
  void apply_outgoing_halo_loads(int block);  // and after its in-block pairs
  // Wall stage likewise over the candidates of wall particles [q, end), from candidate c on.
  void fill_wall_batch(std::size_t& q, std::uint32_t& c, std::size_t end,
                       detail::ContactBatch& b);
  void apply_wall_batch(const detail::ContactBatch& b);
  // Powers of the current contact loads at the current velocities [W]: of their non-elastic
  // parts relative to the walls (negative while dissipating), and of the walls on the grains.
  struct LoadPower {
    double nonelastic = 0.0, wall = 0.0;
  };
  // half_dt > 0: the closing kick (v += half_dt f/m, omega likewise) fused into the same pass.
  LoadPower load_power(double half_dt);
  enum class SumsPass { none, health, energies };  // what the closing pass sums besides the power
  template <bool Spin, SumsPass Pass, bool Ghosts>
  double power_chunk(std::size_t begin, std::size_t end, double half_dt, StepSums& sums);
  // Sleeping grains (sleep_stage.cpp).
  struct FrozenPair {
    std::uint32_t i = 0, j = 0;  // slots, i < j
    Vec3 force = Vec3::Zero();   // elastic load on i from j at rest [N] (on j: minus it)
    double energy = 0.0;         // Hertz energy [J]
  };
  void choose_sleep();
  FrozenPair frozen_pair(std::uint32_t i, std::uint32_t j, double* normal = nullptr) const;
  void run_sleep_stage();
  void sleep_check();
  void wake_check();
  void wake(std::span<const std::uint32_t> slots);  // asleep ones of `slots`, between stages
  void list_sleep_boundary();
  void kick_awake(double half_dt);
  double drift_awake();
  void body_loads_awake();
  double closing_kick_awake(double half_dt);
  void add_wall_power(LoadPower& power) const;
  void save_sleep_state(psy::StateArchive& out) const;
  void restore_sleep_state(const psy::StateArchive& in);
  PairProperties grain_pair(double ri, double mi, int ai, double rj, double mj, int aj) const;
  PairProperties grain_wall(std::size_t i, std::size_t w) const;

  SceneDef def_;
  ParticleStore particles_;
  std::vector<PlaneWall> walls_;
  std::vector<Vec3> external_force_, external_moment_;
  bool external_loads_ = false;  // set_external_loads was called
  std::vector<Vec3> applied_force_;  // set_applied_forces, per slot; empty: none
  double applied_work_ = 0.0;        // [J]
  NeighborList neighbors_;
  std::vector<detail::ContactBatch> batches_, wall_batches_;  // one per thread
  bool uniform_pairs_ = false, uniform_walls_ = false;  // constants written once (see ctor)
  // With threads: the owner-computes partition of the pair list, built for the current list
  // on first use.
  std::unique_ptr<detail::PairBlocks> pair_blocks_;
  // Per listed pair, this step: detail::pair_interacting (it exerted a load: touching or
  // within the near field) | detail::pair_touching.
  std::vector<unsigned char> pair_active_;
  // Per particle, from this step's contacts: the non-elastic force [N], and with the planes
  // it touches sum f_nonelastic . v_wall and sum f_wall . v_wall [W] (set for wall_particles_).
  std::vector<Vec3> dissipative_force_;
  std::vector<double> wall_dissipative_power_, wall_power_;
  std::vector<Vec3> wall_velocity_, wall_point_;  // per plane at position_time_
  std::vector<Vec3> wall_offset_;  // per plane, wall_offset at the last rebuild (scratch)
  std::vector<std::uint32_t> wall_candidate_row_;  // CSR per particle into wall_candidates_
  std::vector<std::uint16_t> wall_candidates_;     // planes it may touch before the next rebuild
  std::vector<std::uint32_t> wall_particles_;      // particles with at least one candidate
  // Per candidate: stick-slip h [m] (carried over rebuilds), and 1 while touching.
  std::vector<Vec3> wall_history_;
  std::vector<unsigned char> wall_touching_;
  std::vector<std::uint32_t> old_wall_row_;  // rebuild scratch: the previous candidates
  std::vector<std::uint16_t> old_wall_candidates_;
  std::vector<Vec3> old_wall_history_;
  std::vector<unsigned char> old_wall_touching_;
  // Stable ids: stable_id_[k] is the id (see particle_snapshot()) of the particle in slot k of
  // particles_ and of every per-particle array here; empty while slot k holds id k.
  std::vector<std::uint32_t> stable_id_;
  // Per slot, 1 for a ghost (import_grains): left out of the ledger and the energies here.
  std::vector<unsigned char> ghost_;
  std::vector<std::uint32_t> global_id_;  // per slot after import_grains (empty: none)
  bool spatial_order_ = false;       // re-sort the slots at rebuilds (choose_spatial_order)
  bool pair_prefetch_ = false;       // the pair loop prefetches second grains (likewise)
  long rebuilds_since_order_ = 0;    // neighbour-list rebuilds since the last check
  std::string spatial_order_reason_;
  std::string prefetch_reason_;      // its part on the prefetch
  long state_version_ = 0;           // bumped by every change of the state the step sums are of
  std::vector<PairMaterial> grain_materials_;  // [a * M + b]
  std::vector<PairMaterial> wall_materials_;   // [w * M + a]
  std::array<double, step_stages.size()> stage_seconds_{};
  double skin_ = 0.0;
  bool auto_skin_ = false;       // no skin in the case: next_skin() at every rebuild
  std::string skin_reason_;
  long built_at_step_ = 0;       // steps() at the list's build
  double r_mean_ = 0.0, r_max_ = 0.0;  // [m]
  // The skins of the builds so far: count, sum, smallest and largest [m].
  std::array<double, 4> skin_stats_{};
  double near_field_cutoff_ = 0.0;
  std::string dt_reason_;
  ImpactSpeed impact_;
  bool mid_step_ = false;  // between begin_step() and finish_step()
  bool spin_free_ = false;  // see spin_free()
  LoadPower last_power_;    // load_power() after the last closing kick (or at t = 0)
  std::vector<double> power_parts_;  // load_power()'s partial sums, one per chunk of grains
  bool keep_sums_ = false;            // keep_step_sums
  long sums_every_ = 1;               // keep_step_sums' energies_every
  SumsPass last_pass_ = SumsPass::none;  // of the last load_power
  std::vector<StepSums> sum_parts_;   // the step sums per chunk of grains
  StepSums sums_;                     // energies of the state at sums_version_, health at health_version_
  long sums_version_ = -1;
  long health_version_ = -1;
  double dissipated_ = 0.0;  // [J]
  double wall_work_ = 0.0;   // [J]
  SleepThresholds sleep_;
  std::vector<unsigned char> asleep_;   // per slot: 1 asleep
  std::vector<double> quiet_since_;     // per slot: end of the last step it was not at rest [s]
  std::vector<Vec3> quiet_position_;    // per slot: its position when it came to rest [m]
  std::vector<Vec3> check_velocity_;    // per slot: its velocity at the last rest check [m/s]
  std::vector<Vec3> unbalance_;         // per sleeper: its net force summed since the last check [N]
  std::vector<Vec3> rest_force_;        // per sleeper: its frozen force at rest, weight included [N]
  std::vector<FrozenPair> frozen_;      // interacting pairs of two sleepers, not in the list
  std::vector<std::uint32_t> awake_;    // awake slots ascending, while sleepers_ > 0
  std::vector<std::uint32_t> mixed_pairs_;  // listed pairs of a sleeper and an awake grain
  std::vector<std::uint32_t> boundary_;     // sleepers of mixed pairs or with moving planes
  std::size_t sleepers_ = 0;
  bool sleep_changed_ = false;  // the lists exclude another set of frozen pairs: rebuild
  bool moving_walls_ = false;   // a plane has a prescribed motion
  double frozen_energy_ = 0.0;  // Hertz energy of frozen_ [J]
  double grain_steps_asleep_ = 0.0;
  long sleep_events_ = 0, wake_events_ = 0, wakes_by_contact_ = 0, wakes_by_force_ = 0;
  std::vector<unsigned char> sleep_scratch_, sleep_blocked_;
  std::vector<double> sleep_cone_;  // per grain at a check: sum of |f_n| of its live pairs [N]
  std::vector<std::uint32_t> sleep_woken_;
  double max_displacement2_ = 0.0;  // since the neighbour list's build, from the drift [m^2]
  double position_time_ = 0.0;  // time the positions refer to while the stages run [s]
  double dt_ = 0.0;
  double time_ = 0.0;
  long steps_ = 0;
};

template <class T>
void World::snapshot_field(std::vector<T> ParticleStore::*field, std::vector<T>& out) const {
  const std::vector<T>& stored = particles_.*field;
  if (stable_id_.empty()) {
    out.assign(stored.begin(), stored.end());
    return;
  }
  out.resize(stored.size());
  for (std::size_t k = 0; k < stored.size(); ++k) out[stable_id_[k]] = stored[k];
}

}  // namespace psy
