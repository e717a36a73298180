// Result file layout of a coupled run (case-format.md), written by CoupledSimulation.
//   /particles/*                      io::describe_particle_output (when grains exist)
//   /rods/elements [E, k]             case node indices (mixed element types: 2-node segments)
//   /rods/position, /rods/rotation, /rods/velocity [F, M, 3]
//   /supports/reaction [F, S, 6]      force and moment on the rod at each support, rods in order
//   /energy/{kinetic, strain, contact, dissipated, external_work, total} [F] (SystemEnergy),
//   and the parts: grain_kinetic, rod_kinetic, grain_contact (grain-grain and grain-wall),
//   rod_contact (rod-rod), grain_rod_contact, grain_rod_dissipated,
//   grain_drag_dissipated, grain_dissipated (grain-grain and grain-wall), grain_wall_work,
//   grain_rod_work_on_grains, grain_rod_work_on_rods, coupling_error [F]; coupling_error =
//   work of the grain-rod forces on grains and rods + the change of their potential + their
//   dissipation, zero for an exact coupling.
//   /stats/* [F]                      CouplingStats so far: seconds (step wall and CPU, dem,
//   broad_phase, rod, rod_assembly, rod_linear) and counts (rod_solves, rod_skips,
//   newton_iterations, factorizations, candidate_pairs, active_contacts, missed_contact_risk,
//   pass_through, deep_first_contact: contact_watch.hpp);
//   differences between frames give the cost of a window of the run (scripts/stats_window.py);
//   with /time/tolerance also step_smallest, step_largest, step_mean [s], steps_rejected.
#include <array>
#include <utility>

#include "coupling/coupled_simulation.hpp"
#include "psy/integrator.hpp"
#include "io/particle_output.hpp"

namespace coupling {

namespace {

using Series = std::pair<const char*, double>;

}  // namespace

std::array<Series, 18> energy_series(const SystemEnergy& e) {
  const double coupling_error =
      e.grain_rod_work_on_grains + e.grain_rod_work_on_rods + e.grain_rod_contact + e.grain_rod_dissipated;
  return {{// the whole system
           {"energy/kinetic", e.kinetic()}, {"energy/strain", e.rod_strain}, {"energy/contact", e.contact()},
           {"energy/dissipated", e.dissipated()}, {"energy/external_work", e.external_work()},
           {"energy/total", e.total()},
           // its parts
           {"energy/grain_kinetic", e.grain_kinetic}, {"energy/rod_kinetic", e.rod_kinetic},
           {"energy/grain_contact", e.grain_contact}, {"energy/rod_contact", e.rod_contact},
           {"energy/grain_rod_contact", e.grain_rod_contact},
           {"energy/grain_rod_dissipated", e.grain_rod_dissipated},
           {"energy/grain_drag_dissipated", e.grain_drag_dissipated},
           {"energy/grain_dissipated", e.grain_dissipated}, {"energy/grain_wall_work", e.grain_wall_work},
           // the grain-rod exchange: its work on both sides, and what it creates or destroys
           {"energy/grain_rod_work_on_grains", e.grain_rod_work_on_grains},
           {"energy/grain_rod_work_on_rods", e.grain_rod_work_on_rods},
           {"energy/coupling_error", coupling_error}}};
}

namespace {

std::array<Series, 16> stats_series(const CouplingStats& s) {
  const auto count = [](long n) { return static_cast<double>(n); };
  return {{// seconds
           {"stats/step_seconds", s.step_seconds}, {"stats/step_cpu_seconds", s.step_cpu_seconds},
           {"stats/dem_seconds", s.dem_seconds}, {"stats/broad_phase_seconds", s.broad_phase_seconds},
           {"stats/rod_seconds", s.rod_seconds}, {"stats/rod_assembly_seconds", s.rod_assembly_seconds},
           {"stats/rod_linear_seconds", s.rod_linear_seconds},
           // counts
           {"stats/rod_solves", count(s.group_solves)}, {"stats/rod_skips", count(s.group_skips)},
           {"stats/newton_iterations", count(s.newton_iterations)},
           {"stats/factorizations", count(s.factorizations)},
           {"stats/candidate_pairs", count(s.candidate_pairs)}, {"stats/active_contacts", count(s.active_contacts)},
           {"stats/missed_contact_risk", count(s.missed_contact_risk)},
           {"stats/pass_through", count(s.pass_through)}, {"stats/deep_first_contact", count(s.deep_first_contact)}}};
}

// With /time/tolerance: the step statistics so far (StepControl), cases/README.md "Result files".
std::array<Series, 4> step_series(const StepControl& c) {
  return {{{"stats/step_smallest", c.smallest()}, {"stats/step_largest", c.largest()},
           {"stats/step_mean", c.mean()}, {"stats/steps_rejected", static_cast<double>(c.rejected())}}};
}

}  // namespace

std::optional<io::EnergyLedger> CoupledSimulation::energy_ledger(bool lower_bound) const {
  if (setup_.static_rods) return std::nullopt;
  const SystemEnergy e = energy(!lower_bound, true);
  const psy::World* world = grains_.world.get();
  const std::optional<psy::World::StepSums> sums = world ? world->step_sums() : std::nullopt;
  const double shadow = sums    ? sums->verlet_shadow
                        : world ? psy::verlet_shadow_term(world->particle_snapshot(), world->dt())
                                : 0.0;
  return io::EnergyLedger{e.total() - shadow, e.kinetic() + e.rod_strain + e.contact(),
                               e.external_work()};
}

void CoupledSimulation::describe_output(io::ResultFile& file) const {
  if (grains_.world) io::describe_particle_output(file, grains_.world->particle_snapshot());
  const RodNumbering& num = rods_.numbering;
  const auto m = static_cast<hsize_t>(num.nodes.size());
  if (m > 0) {
    const std::size_t k = num.elements.empty() ? 2 : num.elements.front().size();
    std::vector<long long> conn;
    for (const std::vector<int>& e : num.elements) conn.insert(conn.end(), e.begin(), e.end());
    file.write_static("rods/elements", {static_cast<hsize_t>(num.elements.size()), k}, conn.data());
    std::vector<double> radius(num.nodes.size());  // the section's, for tubes in ParaView
    for (std::size_t n = 0; n < num.nodes.size(); ++n)
      radius[n] = rods_.groups[static_cast<std::size_t>(num.nodes[n].group)].model->contact_radius(num.nodes[n].node);
    file.write_static("rods/radius", {m}, radius.data());
    for (const char* name : {"rods/position", "rods/rotation", "rods/velocity"})
      file.add_series(name, {m, 3});
    file.add_xdmf_grid({.name = "rods", .points = num.nodes.size(), .elements = num.elements.size(),
                        .nodes_per_element = static_cast<int>(k), .static_scalars = {"radius"},
                        .vectors = {"velocity", "rotation"}});
  }
  if (num.support_count > 0) file.add_series("supports/reaction", {static_cast<hsize_t>(num.support_count), 6});
  for (const Series& s : energy_series(SystemEnergy{})) file.add_series(s.first, {});
  for (const Series& s : stats_series(CouplingStats{})) file.add_series(s.first, {});
  if (adaptive_.control)
    for (const Series& s : step_series(*adaptive_.control)) file.add_series(s.first, {});
}

void CoupledSimulation::write_frame(io::ResultFile& file) const {
  if (grains_.world) io::write_particle_frame(file, grains_.world->particle_snapshot());
  const RodNumbering& num = rods_.numbering;
  if (!num.nodes.empty()) {
    std::vector<double> x(3 * num.nodes.size()), r(x.size()), v(x.size());
    for (std::size_t n = 0; n < num.nodes.size(); ++n) {
      const giraffe::Model& model = *rods_.groups[static_cast<std::size_t>(num.nodes[n].group)].model;
      const int i = num.nodes[n].node;
      const Eigen::Vector3d rot = model.rotation(i);
      for (int c = 0; c < 3; ++c) {
        x[3 * n + c] = model.position(i)[c];
        r[3 * n + c] = rot[c];
        v[3 * n + c] = model.velocity(i)[c];
      }
    }
    file.append("rods/position", x.data());
    file.append("rods/rotation", r.data());
    file.append("rods/velocity", v.data());
  }
  if (num.support_count > 0) {
    const auto reactions = support_reactions();
    std::vector<double> s(6 * reactions.size());
    for (std::size_t k = 0; k < reactions.size(); ++k)
      for (int c = 0; c < 6; ++c) s[6 * k + c] = reactions[k][c];
    file.append("supports/reaction", s.data());
  }
  for (const Series& s : energy_series(energy())) file.append(s.first, &s.second);
  for (const Series& s : stats_series(ledger_.stats)) file.append(s.first, &s.second);
  if (adaptive_.control)
    for (const Series& s : step_series(*adaptive_.control)) file.append(s.first, &s.second);
}

}  // namespace coupling
