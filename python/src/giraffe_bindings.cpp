// granular_rods.giraffe: giraffe's definitions (model_def.hpp) and its Model (model.hpp), as
// README's "giraffe alone" uses them.
#include "bindings.hpp"

#include "giraffe/model.hpp"

namespace granular_rods {

namespace {

void bind_definitions(py::module_& m) {
  py::enum_<giraffe::ElementType>(m, "ElementType", "2-node / 3-node Lagrangian rod elements.")
      .value("linear", giraffe::ElementType::linear)
      .value("quadratic", giraffe::ElementType::quadratic);
  py::enum_<giraffe::Analysis>(m, "Analysis")
      .value("static_analysis", giraffe::Analysis::static_analysis)
      .value("dynamic", giraffe::Analysis::dynamic);
  py::class_<giraffe::MaterialDef>(m, "MaterialDef", "A rod material.")
      .def(py::init([](std::string name, double E, double nu, double rho) {
             return giraffe::MaterialDef{std::move(name), E, nu, rho};
           }),
           py::arg("name") = "", py::arg("youngs_modulus") = 0.0, py::arg("poisson_ratio") = 0.0,
           py::arg("density") = 0.0)
      .def_readwrite("name", &giraffe::MaterialDef::name)
      .def_readwrite("youngs_modulus", &giraffe::MaterialDef::youngs_modulus, "E [Pa]")
      .def_readwrite("poisson_ratio", &giraffe::MaterialDef::poisson_ratio, "nu [-]")
      .def_readwrite("density", &giraffe::MaterialDef::density, "rho [kg/m^3]");
  py::class_<giraffe::SupportDef>(m, "SupportDef", "A supported node; the default clamps node 0 (all six DOFs).")
      .def(py::init<>())
      .def_readwrite("node", &giraffe::SupportDef::node, "rod-local node index")
      .def_readwrite("fix", &giraffe::SupportDef::fix, "ux uy uz rx ry rz held");
  py::bind_vector<std::vector<giraffe::SupportDef>>(m, "SupportDefList");
  py::class_<giraffe::RodDef>(m, "RodDef", "One rod: its nodes, element type, section and supports.")
      .def(py::init<>())
      .def_readwrite("name", &giraffe::RodDef::name)
      .def_readwrite("nodes", &giraffe::RodDef::nodes, "node positions [m], mid-nodes included (straight_nodes)")
      .def_readwrite("element", &giraffe::RodDef::element)
      .def_readwrite("material", &giraffe::RodDef::material, "index into ModelDef.materials")
      .def_readwrite("diameter", &giraffe::RodDef::diameter, "circular solid section [m]")
      .def_readwrite("supports", &giraffe::RodDef::supports)
      .def_readwrite("initial_velocity", &giraffe::RodDef::initial_velocity, "[m/s], uniform");
  py::class_<giraffe::LoadDef>(m, "LoadDef", "A nodal load (spatial, constant unless given a history).")
      .def(py::init<>())
      .def_readwrite("rod", &giraffe::LoadDef::rod)
      .def_readwrite("node", &giraffe::LoadDef::node, "global node index")
      .def_readwrite("force", &giraffe::LoadDef::force, "[N]")
      .def_readwrite("moment", &giraffe::LoadDef::moment, "[N m]");
  py::class_<giraffe::SolverDef>(m, "SolverDef", "Analysis type and Newton-Newmark settings.")
      .def(py::init<>())
      .def_readwrite("analysis", &giraffe::SolverDef::analysis)
      .def_readwrite("increments", &giraffe::SolverDef::increments, "static: load increments");
  py::bind_vector<std::vector<giraffe::MaterialDef>>(m, "MaterialDefList");
  py::bind_vector<std::vector<giraffe::RodDef>>(m, "RodDefList");
  py::bind_vector<std::vector<giraffe::LoadDef>>(m, "LoadDefList");
  py::class_<giraffe::ModelDef>(m, "ModelDef",
                                "A rod model as plain data; Model solves it. Lists are edited in "
                                "place (model.rods.append(...)).")
      .def(py::init<>())
      .def_readwrite("materials", &giraffe::ModelDef::materials)
      .def_readwrite("rods", &giraffe::ModelDef::rods)
      .def_readwrite("loads", &giraffe::ModelDef::loads)
      .def_readwrite("gravity", &giraffe::ModelDef::gravity, "[m/s^2]")
      .def_readwrite("solver", &giraffe::ModelDef::solver);
  m.def("straight_nodes", &giraffe::straight_nodes, py::arg("start"), py::arg("end"), py::arg("elements"),
        py::arg("element"), "Nodes of a straight rod of `elements` elements from start to end [m].");
}

void bind_model(py::module_& m) {
  py::class_<giraffe::StepStatus>(m, "StepStatus", "The result of Model.step or Model.solve_static.")
      .def_readonly("converged", &giraffe::StepStatus::converged)
      .def_readonly("substeps", &giraffe::StepStatus::substeps, "converged substeps (1 without cut-back)")
      .def_readonly("cuts", &giraffe::StepStatus::cuts, "step halvings")
      .def_readonly("iterations", &giraffe::StepStatus::iterations, "Newton iterations")
      .def_readonly("message", &giraffe::StepStatus::message, "what failed when not converged")
      .def("__bool__", [](const giraffe::StepStatus& s) { return s.converged; });
  py::class_<giraffe::Energies>(m, "Energies", "Rod energies [J].")
      .def_readonly("kinetic", &giraffe::Energies::kinetic)
      .def_readonly("strain", &giraffe::Energies::strain)
      .def_readonly("contact", &giraffe::Energies::contact)
      .def_readonly("dissipated", &giraffe::Energies::dissipated)
      .def_readonly("external_work", &giraffe::Energies::external_work);
  py::class_<giraffe::Model>(m, "Model",
                             "The rod model built from a ModelDef (Newton on geometrically exact "
                             "rods; dynamics by Newmark / generalized-alpha).")
      .def(py::init<const giraffe::ModelDef&>(), py::arg("definition"))
      .def("step", [](giraffe::Model& model, double dt) { return model.step(dt); }, py::arg("dt"),
           py::call_guard<py::gil_scoped_release>(), "One dynamic step of dt [s], cut back on failure.")
      .def("solve_static", [](giraffe::Model& model, int increments) { return model.solve_static(increments); },
           py::arg("increments") = 1, py::call_guard<py::gil_scoped_release>(),
           "Static solution: the load factor to 1 in `increments` equal increments.")
      .def_property_readonly("time", &giraffe::Model::time, "[s] (statics: the load factor)")
      .def_property_readonly("node_count", &giraffe::Model::node_count)
      .def("position", &giraffe::Model::position, py::arg("node"), "[m] (a copy)")
      .def("velocity", &giraffe::Model::velocity, py::arg("node"), "[m/s] (a copy)")
      .def("rotation", &giraffe::Model::rotation, py::arg("node"), "rotation vector [rad]")
      .def("energies", &giraffe::Model::energies);
}

}  // namespace

void register_giraffe(py::module_& m) {
  bind_definitions(m);
  bind_model(m);
}

}  // namespace granular_rods
