#pragma once
// The energy guard of the time loop: a run whose total energy grows beyond what its ledger
// explains is stopped (exit status 1), with the step, the time, the growth and the likely cause.
//
// Ledger: total = kinetic + strain + contact + dissipated - external_work stays at its initial
// value E0 up to the integrators' error (cases/README.md, "Result files"). The guard takes the
// grains' part as the energy velocity-Verlet conserves (psy::verlet_shadow_term), so that a
// stable but coarse step, whose measured energy swings by 1/(1 - (omega dt)^2/4) in a sustained
// contact, is not taken for a blow-up. Growth is measured
// against the energy scale
//   S(t) = stored(0) + max over s <= t of |external_work(s)|,   stored = kinetic + strain + contact,
// where "0" is the state after the first step (a coupled run's grain-rod contact energy exists
// only once the rods have been solved with the grains),
// the energy the case held at the start plus the most its loads, gravity and moving walls have
// put in or taken out: (E(t) - E0) / S(t) > threshold stops the run. An unstable step creates
// energy out of nothing, so it grows without bound while S does not; a loss (dissipation not in
// the ledger, e.g. psy's drag) never trips it. While S = 0 (nothing moves, nothing loads) there
// is nothing to compare with and the guard waits.
//
// Cost: every kLowerEvery steps the guard checks a lower bound of the total that leaves out the
// energies costly to sum and never negative (psy's Hertz contact energy, a loop over all pairs
// and walls: +55 % of a step of the 2,800-grain settling column); every kExactEvery steps the
// whole total. A blow-up throws grains apart, so its kinetic energy alone passes the bound
// within a step or two of it: the run stops at most kLowerEvery steps later, while the grains'
// health check (io::check_grains, every step) stops one whose grain moves a radius in a step.
// The grains' kinetic and potential energy and the Verlet term come from psy's step sums
// (psy::World::keep_step_sums), taken in the closing kick's pass on the steps the guard
// checks, not from passes of their own.
#include <optional>
#include <string>
#include <vector>

#include "psy/state_archive.hpp"
#include "psy/step_limits.hpp"

namespace io {

// The ledger as the guard needs it [J].
struct EnergyLedger {
  double total = 0.0;          // kinetic + strain + contact + dissipated - external_work
                               // - psy::verlet_shadow_term (the grains' modified energy)
  double stored = 0.0;         // kinetic + strain + contact
  double external_work = 0.0;  // loads, gravity, prescribed motions, moving walls
};

// Default of /solver/energy_guard: the largest growth (E - E0) / S accepted.
// Half the scale: far above the integrators' error at the shipped steps (largest growth over
// 0.3 s of the paper's sieves 0.025, 6.2's first 4 ms 0.004, 6.1 below 1e-5) and above the
// oscillation of the energy measured along a stable velocity-Verlet trajectory in a sustained
// linear contact, 1/(1 - (omega dt)^2/4) - 1, up to omega dt = 1.15; a blow-up passes it within
// a few steps.
inline constexpr double kDefaultEnergyGuard = 0.5;

class EnergyGuard {
 public:
  static constexpr long kLowerEvery = 10;   // steps between checks of the lower bound
  static constexpr long kExactEvery = 200;  // steps between checks of the whole total
  static_assert(kExactEvery % kLowerEvery == 0);

  // threshold <= 0: off. `limits`: the run's step limits, named as the likely cause.
  EnergyGuard(double threshold, std::vector<psy::StepLimit> limits);

  bool active() const { return threshold_ > 0.0; }
  // Whether the guard checks after step `step`, and whether with the whole total (else a lower
  // bound will do).
  static bool due(long step) { return step % kLowerEvery == 0; }
  static bool exact_due(long step) { return step % kExactEvery == 0; }
  // The line printed before the first step (what the guard does, or that it is off).
  std::string describe() const;
  // Records the reference state (after the first step).
  void start(const EnergyLedger& e);
  // The stop message when the growth exceeds the threshold (step, time: of the state `e`, whose
  // total may be a lower bound), else nothing.
  std::optional<std::string> check(const EnergyLedger& e, long step, double time);
  double largest_growth() const { return largest_growth_; }  // so far [-]
  // Restart checkpoint: the reference state and the largest growth so far.
  void save_state(psy::StateArchive& out, const std::string& prefix) const;
  void restore_state(const psy::StateArchive& in, const std::string& prefix);

 private:
  std::string likely_cause() const;

  double threshold_ = 0.0;
  std::vector<psy::StepLimit> limits_;
  bool started_ = false;
  double e0_ = 0.0, stored0_ = 0.0, work_max_ = 0.0;
  double largest_growth_ = 0.0;
};

}  // namespace io
