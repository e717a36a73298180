// Restart checkpoint of the coupled step (coupled_simulation.hpp): psy under "psy/", rod
// group g under "giraffe/<g>/", the exchange and the host's own state under "coupling/".
#include <stdexcept>
#include <string>

#include "coupling/coupled_simulation.hpp"

namespace coupling {

namespace {

// CouplingStats in declaration order: the counters, then the seconds.
std::vector<std::int64_t> counters(const CouplingStats& s) {
  return {s.group_solves, s.group_skips, s.newton_iterations, s.factorizations, s.candidate_pairs,
          s.active_contacts, s.missed_contact_risk, s.pass_through, s.deep_first_contact,
          s.components_solved, s.components_skipped, s.cuts, s.full_newton_retries};
}

std::vector<double> seconds(const CouplingStats& s) {
  return {s.first_contact_time, s.step_seconds, s.step_cpu_seconds, s.dem_seconds,
          s.broad_phase_seconds, s.rod_seconds, s.rod_assembly_seconds, s.rod_linear_seconds};
}

}  // namespace

void CoupledSimulation::save_state(psy::StateArchive& out) {
  if (world_) {
    psy::StateArchive grains;
    world_->save_state(grains);
    out.merge(grains, "psy/");
  }
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    giraffe::StateArrays model;
    groups_[g].model->save_state(model);
    psy::StateArchive rods;
    rods.reals = std::move(model.reals);
    rods.integers = std::move(model.integers);
    out.merge(rods, "giraffe/" + std::to_string(g) + "/");
    out.put("coupling/last_travel/" + std::to_string(g), groups_[g].last_travel);
  }
  out.put("coupling/time", time_);
  out.put_integer("coupling/steps", steps_);
  for (const auto& [name, loads] : exchanged()) {
    out.put_all("coupling/" + name + "/force", loads->force);
    out.put_all("coupling/" + name + "/moment", loads->moment);
  }
  out.put("coupling/work_on_grains", work_on_grains_);
  out.put("coupling/drag_dissipated", drag_dissipated_);
  out.put_integers("coupling/warned",
                   std::vector<int>{warned_margin_, warned_pass_through_, warned_deep_contact_});
  out.put_integers("coupling/stats/counters", counters(stats_));
  out.put_all("coupling/stats/seconds", seconds(stats_));
  if (control_) {
    control_->save_state(out, "coupling/step_control/");
    out.put("coupling/step_control/last_h", last_h_);
  }
}

void CoupledSimulation::restore_state(const psy::StateArchive& in) {
  if (world_) world_->restore_state(in.under("psy/"));
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    psy::StateArchive rods = in.under("giraffe/" + std::to_string(g) + "/");
    groups_[g].model->restore_state(giraffe::StateArrays{std::move(rods.reals), std::move(rods.integers)});
    groups_[g].last_travel = in.real("coupling/last_travel/" + std::to_string(g));
  }
  if (in.reals.contains("coupling/last_travel/" + std::to_string(groups_.size())))
    throw std::invalid_argument("the checkpoint holds more rod groups than this case");
  time_ = in.real("coupling/time");
  steps_ = static_cast<long>(in.integer_in("coupling/steps", 0, psy::kMaxRestoredCount));
  const long n = static_cast<long>(current_.force.size());
  for (const auto& [name, loads] : exchanged()) {
    in.get_all("coupling/" + name + "/force", loads->force, n);
    in.get_all("coupling/" + name + "/moment", loads->moment, n);
  }
  work_on_grains_ = in.real("coupling/work_on_grains");
  drag_dissipated_ = in.real("coupling/drag_dissipated");
  std::vector<int> warned;
  in.get_integers_in("coupling/warned", warned, 3, 0, 1);
  warned_margin_ = warned[0] != 0;
  warned_pass_through_ = warned[1] != 0;
  warned_deep_contact_ = warned[2] != 0;
  std::vector<std::int64_t> c;
  // each within [0, 2^53], so that the cost line's sums and ratios of them cannot overflow
  in.get_integers_in("coupling/stats/counters", c, static_cast<long>(counters(stats_).size()), 0,
                     psy::kMaxRestoredCount);
  stats_.group_solves = c[0], stats_.group_skips = c[1], stats_.newton_iterations = c[2];
  stats_.factorizations = c[3], stats_.candidate_pairs = c[4], stats_.active_contacts = c[5];
  stats_.missed_contact_risk = c[6], stats_.pass_through = c[7], stats_.deep_first_contact = c[8];
  stats_.components_solved = c[9], stats_.components_skipped = c[10], stats_.cuts = c[11];
  stats_.full_newton_retries = c[12];
  std::vector<double> s;
  in.get_all("coupling/stats/seconds", s, static_cast<long>(seconds(stats_).size()));
  stats_.first_contact_time = s[0], stats_.step_seconds = s[1], stats_.step_cpu_seconds = s[2];
  stats_.dem_seconds = s[3], stats_.broad_phase_seconds = s[4], stats_.rod_seconds = s[5];
  stats_.rod_assembly_seconds = s[6], stats_.rod_linear_seconds = s[7];
  if (control_) {
    if (!in.reals.contains("coupling/step_control/last_h"))
      throw std::invalid_argument("the checkpoint was written with fixed steps: restart without /time/tolerance");
    control_->restore_state(in, "coupling/step_control/");
    last_h_ = in.real("coupling/step_control/last_h");
  }
}

}  // namespace coupling
