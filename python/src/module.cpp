// granular_rods._core: the extension the package granular_rods re-exports (python/README.md).
#include "bindings.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() =
      "Grains (DEM, psy) and thin flexible rods (FEM, giraffe) coupled as in Gay Neto & Campello "
      "(2016): run and step case files, read their state as numpy arrays, force the grains; "
      "psy and giraffe alone in the submodules psy and giraffe.";
  granular_rods::register_errors(m);
  granular_rods::register_case(m);
  granular_rods::register_simulation(m);
  pybind11::module_ psy = m.def_submodule("psy", "The DEM engine alone: a scene is plain data, World steps it.");
  granular_rods::register_psy(psy);
  pybind11::module_ giraffe = m.def_submodule("giraffe", "The rod FEM solver alone: a model is plain data, Model solves it.");
  granular_rods::register_giraffe(giraffe);
}
