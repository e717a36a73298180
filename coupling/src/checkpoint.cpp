// Restart checkpoint of the coupled step (coupled_simulation.hpp): psy under "psy/", rod
// group g under "giraffe/<g>/", the exchange and the host's own state under "coupling/".
#include <array>
#include <stdexcept>
#include <string>
#include <utility>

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

// The exchanged loads a step reads, by their names in the checkpoint: all but at_substep_end
// (rebuilt by every substep).
std::array<std::pair<std::string, GrainLoads*>, 4> exchanged(GrainRodReactions& r) {
  return {{{"current", &r.at_step_start}, {"next", &r.at_step_end}, {"previous", &r.at_previous_step_start},
           {"applied", &r.last_applied}}};
}

}  // namespace

void CoupledSimulation::save_state(psy::StateArchive& out) {
  if (grains_.world) {
    psy::StateArchive grains;
    grains_.world->save_state(grains);
    out.merge(grains, "psy/");
  }
  for (std::size_t g = 0; g < rods_.groups.size(); ++g) {
    giraffe::StateArrays model;
    rods_.groups[g].model->save_state(model);
    psy::StateArchive rods;
    rods.reals = std::move(model.reals);
    rods.integers = std::move(model.integers);
    out.merge(rods, "giraffe/" + std::to_string(g) + "/");
    out.put("coupling/last_travel/" + std::to_string(g), rods_.groups[g].last_travel);
  }
  out.put("coupling/time", ledger_.time);
  out.put_integer("coupling/steps", ledger_.steps);
  for (const auto& [name, loads] : exchanged(reactions_)) {
    out.put_all("coupling/" + name + "/force", loads->force);
    out.put_all("coupling/" + name + "/moment", loads->moment);
  }
  out.put("coupling/work_on_grains", grains_.books.work_of_rods);
  out.put("coupling/drag_dissipated", grains_.books.drag_dissipated);
  const WarningsGiven& w = ledger_.warned;
  out.put_integers("coupling/warned", std::vector<int>{w.search_margin, w.pass_through, w.deep_contact});
  out.put_integers("coupling/stats/counters", counters(ledger_.stats));
  out.put_all("coupling/stats/seconds", seconds(ledger_.stats));
  if (adaptive_.control) {
    adaptive_.control->save_state(out, "coupling/step_control/");
    out.put("coupling/step_control/last_h", adaptive_.last_h);
  }
}

void CoupledSimulation::restore_state(const psy::StateArchive& in) {
  if (grains_.world) grains_.world->restore_state(in.under("psy/"));
  std::vector<RodGroup>& groups = rods_.groups;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    psy::StateArchive rods = in.under("giraffe/" + std::to_string(g) + "/");
    groups[g].model->restore_state(giraffe::StateArrays{std::move(rods.reals), std::move(rods.integers)});
    groups[g].last_travel = in.real("coupling/last_travel/" + std::to_string(g));
  }
  if (in.reals.contains("coupling/last_travel/" + std::to_string(groups.size())))
    throw std::invalid_argument("the checkpoint holds more rod groups than this case");
  ledger_.time = in.real("coupling/time");
  ledger_.steps = static_cast<long>(in.integer_in("coupling/steps", 0, psy::kMaxRestoredCount));
  const long n = static_cast<long>(reactions_.at_step_start.force.size());
  for (const auto& [name, loads] : exchanged(reactions_)) {
    in.get_all("coupling/" + name + "/force", loads->force, n);
    in.get_all("coupling/" + name + "/moment", loads->moment, n);
  }
  grains_.books.work_of_rods = in.real("coupling/work_on_grains");
  grains_.books.drag_dissipated = in.real("coupling/drag_dissipated");
  std::vector<int> warned;
  in.get_integers_in("coupling/warned", warned, 3, 0, 1);
  ledger_.warned.search_margin = warned[0] != 0;
  ledger_.warned.pass_through = warned[1] != 0;
  ledger_.warned.deep_contact = warned[2] != 0;
  CouplingStats& stats = ledger_.stats;
  std::vector<std::int64_t> c;
  // each within [0, 2^53], so that the cost line's sums and ratios of them cannot overflow
  in.get_integers_in("coupling/stats/counters", c, static_cast<long>(counters(stats).size()), 0,
                     psy::kMaxRestoredCount);
  stats.group_solves = c[0], stats.group_skips = c[1], stats.newton_iterations = c[2];
  stats.factorizations = c[3], stats.candidate_pairs = c[4], stats.active_contacts = c[5];
  stats.missed_contact_risk = c[6], stats.pass_through = c[7], stats.deep_first_contact = c[8];
  stats.components_solved = c[9], stats.components_skipped = c[10], stats.cuts = c[11];
  stats.full_newton_retries = c[12];
  std::vector<double> s;
  in.get_all("coupling/stats/seconds", s, static_cast<long>(seconds(stats).size()));
  stats.first_contact_time = s[0], stats.step_seconds = s[1], stats.step_cpu_seconds = s[2];
  stats.dem_seconds = s[3], stats.broad_phase_seconds = s[4], stats.rod_seconds = s[5];
  stats.rod_assembly_seconds = s[6], stats.rod_linear_seconds = s[7];
  if (adaptive_.control) {
    if (!in.reals.contains("coupling/step_control/last_h"))
      throw std::invalid_argument("the checkpoint was written with fixed steps: restart without /time/tolerance");
    adaptive_.control->restore_state(in, "coupling/step_control/");
    adaptive_.last_h = in.real("coupling/step_control/last_h");
  }
}

}  // namespace coupling
