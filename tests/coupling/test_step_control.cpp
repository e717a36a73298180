// Error-controlled host steps (/time/tolerance: coupling/step_control.hpp, adaptive_step.cpp):
// the controller's rule, and on example 6.1 the step growing in free flight and shrinking into
// the contact, the DEM substeps following it at psy's Eq. (37) step, rejected steps that leave
// psy and the exchange untouched, and the achieved error falling with the tolerance.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "coupling/simulation.hpp"
#include "coupling/step_control.hpp"
#include "coupling_cases.hpp"

namespace {

struct Trace {
  std::vector<double> t, h;
  double tip_error = 0.0;  // largest |x_tip - x_tip,ref| over the run [m] (with a reference)
};

constexpr double kEnd = 1.2e-3;  // first contact at 6.25e-4 s, the grain thrown back by 1.1e-3 s

// 6.1 with the largest step 2e-5 s and psy at its Eq. (37) step ("auto" substeps).
coupling::CaseDef adaptive_6_1(double tolerance) {
  coupling::CaseDef c = coupling_test::paper_6_1_elastic(2e-5, kEnd);
  c.stepping.dem_substeps_auto = true;
  c.stepping.tolerance = tolerance;
  return c;
}

}  // namespace

TEST_CASE("step control: the elementary controller within [0.2, 2], redo above 2 tol, landing on stops",
          "[coupling][step_control]") {
  coupling::StepControl c(1e-4, 1.0, 1.0, 1e-3, 0.0);
  using V = coupling::StepControl::Verdict;
  CHECK(c.judge(0.0, 0.5, 0.0) == V::keep);
  CHECK(c.proposal() == 1.0);  // grown by 2, held at h_max
  CHECK(c.judge(0.0, 0.5, 1e-4 * 0.9 * 0.9 * 0.9) == V::keep);
  CHECK(c.proposal() == Approx(0.5));  // 0.9 (tol/err)^(1/3) = 1
  CHECK(c.judge(0.0, 0.5, 1.9e-4) == V::keep);  // above tol, below 2 tol: kept, shortened
  CHECK(c.proposal() < 0.5);
  CHECK(c.judge(0.0, 0.5, 1.0) == V::redo);
  CHECK(c.proposal() == Approx(0.1));  // at most 5x shorter
  CHECK(c.rejected() == 1);
  CHECK(c.accepted() == 3);
  coupling::StepControl at_min(1e-4, 1.0, 1.0, 1e-3, 0.0);
  CHECK(at_min.judge(0.0, 1e-3, 1.0) == V::keep_at_min);
  // a step ends on the stop, or halves what is left rather than leave a sliver
  coupling::StepControl s(1e-4, 1.0, 1.0, 1e-3, 0.0);
  CHECK(s.next_end(0.0, 0, 0.7) == 0.7);
  CHECK(s.next_end(0.0, 0, 1.3) == Approx(0.65));
  CHECK(s.next_end(0.0, 0, 5.0) == 1.0);
  // on a grid: whole grid steps, at most h_max / grid of them, the stop rounded to the grid
  coupling::StepControl g(1e-4, 1.0, 1.0, 1e-3, 0.1);
  CHECK(g.next_end(0.3, 3, 5.0) == Approx(1.3));
  CHECK(g.next_end(0.3, 3, 0.74) == Approx(0.7));
}

TEST_CASE("time.tolerance on 6.1: long steps in free flight, short in the contact, whole psy substeps",
          "[coupling][step_control]") {
  const coupling::CaseDef c = adaptive_6_1(1e-6);
  const auto sim = coupling::make_simulation(c, true);
  const coupling::StepControl* control = sim->step_control();
  REQUIRE(control != nullptr);
  const double psy_dt = sim->world()->dt();
  const coupling::ResolvedCase r = coupling::resolve_case(c);
  psy::SceneDef scene = r.grains->def;
  scene.dt = 0.0;
  CHECK(psy_dt <= psy::choose_time_step(scene, r.grains->impact).dt * (1.0 + 1e-9));  // Eq. (37)
  double free_flight = 0.0, contact = 1.0;
  const double e0 = sim->energy().total(), scale = sim->energy().kinetic();
  double drift = 0.0;
  while (sim->time() < kEnd - 1e-12) {
    const double t0 = sim->time();
    sim->advance();
    const double h = sim->time() - t0;
    const double substeps = h / psy_dt;
    CHECK(substeps == Approx(std::round(substeps)).margin(1e-6));  // whole psy steps
    CHECK(h <= 2e-5 * (1.0 + 1e-9));
    // psy's clock follows the host's: no rejected step left its substeps behind
    CHECK(sim->world()->time() == Approx(sim->time()).epsilon(1e-9));
    if (sim->time() < 6.0e-4) free_flight = std::max(free_flight, h);
    if (sim->stats().active_contacts > 0 && sim->time() < 1.0e-3) contact = std::min(contact, h);
    drift = std::max(drift, std::abs(sim->energy().total() - e0) / scale);
  }
  INFO("free flight " << free_flight << " s, contact " << contact << " s, " << control->summary() << ", drift " << drift);
  CHECK(free_flight == Approx(2e-5));          // the largest step: the rod is at rest
  CHECK(contact < 2e-5 / 4);                   // shortened into the contact
  CHECK(control->rejected() > 0);              // the contact's first steps are redone
  CHECK(drift < 2e-3);                         // rejected steps returned the exchange's ledgers
}

TEST_CASE("time.tolerance: the rod's error falls with the tolerance", "[coupling][step_control]") {
  // reference: fixed steps of psy's own step, the finest the adaptive runs can take
  coupling::CaseDef fixed = adaptive_6_1(0.0);
  fixed.run.dt = coupling::make_simulation(fixed, true)->world()->dt();
  fixed.stepping.dem_substeps_auto = false;
  std::vector<double> errors;
  for (double tol : {1e-4, 1e-5, 1e-6}) {
    const auto sim = coupling::make_simulation(adaptive_6_1(tol), true);
    const auto ref = coupling::make_simulation(fixed, true);
    const int tip = sim->rod_node_count() - 1;
    double err = 0.0;
    for (int frame = 1; frame <= 12; ++frame) {  // frames 1e-4 s apart: the steps land on them
      const double stop = frame * 1e-4;
      while (sim->time() < stop - 1e-12) {
        sim->land_on(stop);
        sim->advance();
      }
      while (ref->time() < sim->time() - 0.5 * ref->dt()) ref->advance();
      err = std::max(err, (sim->rod_position(tip) - ref->rod_position(tip)).norm());
    }
    INFO("tolerance " << tol << ": tip error " << err << " m, " << sim->step_control()->summary());
    errors.push_back(err);
  }
  CHECK(errors[1] < errors[0]);
  CHECK(errors[2] < errors[1]);
}
