// granular_rods.Simulation, .Grains and .Rods as Python sees them (simulation.hpp).
#include "bindings.hpp"
#include "particle_views.hpp"
#include "simulation.hpp"

#include "io/checkpoint_file.hpp"

namespace granular_rods {

namespace {

// sim.grains and sim.rods: views of one simulation (which they keep alive).
struct Grains {
  py::object owner;
  Simulation& sim() const { return owner.cast<Simulation&>(); }
  const psy::ParticleStore& store() const { return sim().grain_state(); }
};

struct Rods {
  py::object owner;
  Simulation& sim() const { return owner.cast<Simulation&>(); }
};

std::unique_ptr<Simulation> restart(const std::string& path, const py::object& overrides,
                                    std::optional<int> threads, bool quiet) {
  const io::StoredCase stored = io::read_stored_case(path);
  const std::string name = stored.case_file.empty() ? path : stored.case_file;
  const Case c = make_case(io::Document::from_text(stored.json, name), overrides);
  return std::make_unique<Simulation>(c, path, threads, quiet, true);
}

using Vec3s = std::vector<Eigen::Vector3d>;

void bind_grains(py::module_& m) {
  py::class_<Grains> grains(m, "Grains",
                     "The grains of a Simulation, in id order (the case's particles, then the "
                     "generated ones), as the result file holds them. Each array is a read-only "
                     "numpy view (owndata False) on the simulation's id-order copy of psy's "
                     "grains, updated in place by every step and valid while the simulation "
                     "lives; copy it to keep a value.");
  bind_particle_arrays(grains);
  grains.def_property(
          "external_force",
          [](const Grains& g) { return vec3_view(g.sim().external_force(), g.owner, true); },
          [](const Grains& g, const py::array_t<double>& values) {
            Vec3s& f = g.sim().external_force();
            const auto v = values.unchecked<2>();
            if (v.shape(0) != static_cast<py::ssize_t>(f.size()) || v.shape(1) != 3)
              throw py::value_error("external_force: an (N, 3) array, N the number of grains");
            for (py::ssize_t i = 0; i < v.shape(0); ++i) f[static_cast<std::size_t>(i)] = {v(i, 0), v(i, 1), v(i, 2)};
          },
          "(N, 3) writable forces of your own on the grains [N] (a drag from your own field, a "
          "push), zero until set: added to the grains' forces on every following step and held "
          "until changed; a force set between steps acts from that time on. Their work is "
          "booked as external work (energy['grain_applied_work']), so the energy guard and the "
          "ledger account for it; checkpoints keep them.");
}

void bind_rods(py::module_& m) {
  py::class_<Rods>(m, "Rods",
                   "The rod nodes of a Simulation in the case's numbering: rods in order, each "
                   "rod's nodes from its start (mid-nodes included), as the result file's /rods. "
                   "Read-only numpy arrays (owndata False) gathered from giraffe's models once "
                   "per step (the nodes of one rod may sit in several solver groups), updated in "
                   "place by the next read after a step.")
      .def("__len__", [](const Rods& r) { return r.sim().host().rod_node_count(); })
      .def_property_readonly("position", [](const Rods& r) { return vec3_view(r.sim().rod_state().position, r.owner); },
                             "(M, 3) node positions [m]")
      .def_property_readonly("velocity", [](const Rods& r) { return vec3_view(r.sim().rod_state().velocity, r.owner); },
                             "(M, 3) node velocities [m/s]")
      .def_property_readonly("rotation", [](const Rods& r) { return vec3_view(r.sim().rod_state().rotation, r.owner); },
                             "(M, 3) rotation vectors from the reference triads [rad]")
      .def_property_readonly(
          "names",
          [](const Rods& r) {
            std::vector<std::string> names;
            for (const giraffe::RodDef& rod : r.sim().host().definition().rods.rods) names.push_back(rod.name);
            return names;
          },
          "The rods' names, in order.")
      .def_property_readonly(
          "offsets",
          [](const Rods& r) {
            std::vector<long> first{0};
            for (const giraffe::RodDef& rod : r.sim().host().definition().rods.rods)
              first.push_back(first.back() + static_cast<long>(rod.nodes.size()));
            return py::array_t<long>(static_cast<py::ssize_t>(first.size()), first.data());
          },
          "(R + 1,) first node of each rod and the node count: rod k's nodes are "
          "position[offsets[k]:offsets[k + 1]].");
}

}  // namespace

void register_simulation(py::module_& m) {
  bind_grains(m);
  bind_rods(m);
  py::class_<Simulation>(
      m, "Simulation",
      "A case run by the giraffe host (psy alone when it has no rods): the coupled DEM-FEM step "
      "of Sect. 5, with the executables' time loop. With `output` it writes the same result "
      "file as `giraffe CASE -o output`: a frame at t = 0 and every /time/output_interval, "
      "restart checkpoints, the energy guard; a run that reaches /time/end is completed, its "
      "file closed. threads: OpenMP threads (None: the executables' automatic choice; results "
      "are bit-identical for any count). quiet: print nothing (else what the executables print).")
      .def(py::init<const Case&, const std::optional<std::string>&, std::optional<int>, bool>(),
           py::arg("case"), py::arg("output") = py::none(), py::arg("threads") = py::none(),
           py::arg("quiet") = true)
      .def_static("restart", &restart, py::arg("path"), py::arg("set") = py::none(),
                  py::arg("threads") = py::none(), py::arg("quiet") = true,
                  "Continues the result file at `path` from its newest checkpoint (--restart), "
                  "bit-identically; `set` overrides the stored case (e.g. a later /time/end).")
      .def("run", [](py::object self, std::optional<double> until) { self.cast<Simulation&>().run(until, self); },
           py::arg("until") = py::none(),
           "Steps to time `until` [s] (None: /time/end), landing on it with error-controlled "
           "steps. Releases the GIL while the solvers run; Ctrl-C stops it between two steps, "
           "writes a checkpoint, closes the file (status \"interrupted\") and raises "
           "KeyboardInterrupt. RunFailure when the run cannot go on.")
      .def("step", [](py::object self, long n) { self.cast<Simulation&>().step(n, self); }, py::arg("n") = 1,
           "Takes n steps (fewer at /time/end), as run() does.")
      .def("on_step", &Simulation::on_step, py::arg("callback"), py::arg("every") = 1,
           "Calls callback(sim) after every `every`-th step (by step count) of run() and step(), "
           "between steps: it may read the state and set grains.external_force. A callback that "
           "returns False stops run() after that step.")
      .def("close", &Simulation::close,
           "Ends the run: before /time/end a checkpoint of the state reached and status "
           "\"interrupted\" (restart() continues it), at its end \"completed\"; closes the file.")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](Simulation& s, const py::args&) { s.close(); })
      .def_property_readonly("time", [](const Simulation& s) { return s.host().time(); }, "Simulated time [s].")
      .def_property_readonly("dt", [](const Simulation& s) { return s.host().dt(); },
                             "The step [s] (with /time/tolerance: the last one taken).")
      .def_property_readonly("steps", [](const Simulation& s) { return s.host().steps(); }, "Steps taken.")
      .def_property_readonly("end", [](const Simulation& s) { return s.run_def().end; }, "/time/end [s].")
      .def_property_readonly("output_interval", [](const Simulation& s) { return s.run_def().output_interval; },
                             "Simulated time between frames [s], as planned.")
      .def_property_readonly("output", &Simulation::output, "The result file's path, or None.")
      .def_property_readonly("threads", &Simulation::threads, "The OpenMP threads its steps use.")
      .def_property_readonly("status", &Simulation::status,
                             "\"running\", or how the run ended: \"completed\", \"stopped\", \"interrupted\".")
      .def_property_readonly("energy", &Simulation::energy,
                             "The energy ledger now [J], the result file's /energy/* terms by name "
                             "(kinetic, strain, contact, dissipated, external_work, total and "
                             "their parts), and grain_applied_work (external_force's work).")
      .def_property_readonly("stability", &Simulation::stability,
                             "The stability report's lines: each limit of the step with dt's "
                             "ratio to it, and the energy guard.")
      .def_property_readonly("grains", [](py::object self) { return Grains{self}; }, "The grains (Grains).")
      .def_property_readonly("rods", [](py::object self) { return Rods{self}; }, "The rod nodes (Rods).");
}

}  // namespace granular_rods
