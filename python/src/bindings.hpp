#pragma once
// What the parts of the module granular_rods share: the list types bound by reference (so that
// scene.materials.append(...) changes the scene), the numpy views, the errors, and each part's
// registration function (module.cpp calls them).
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl_bind.h>

#include "giraffe/model_def.hpp"
#include "psy/scene_def.hpp"

PYBIND11_MAKE_OPAQUE(std::vector<psy::MaterialDef>)
PYBIND11_MAKE_OPAQUE(std::vector<psy::ParticleDef>)
PYBIND11_MAKE_OPAQUE(std::vector<psy::WallDef>)
PYBIND11_MAKE_OPAQUE(std::vector<giraffe::MaterialDef>)
PYBIND11_MAKE_OPAQUE(std::vector<giraffe::RodDef>)
PYBIND11_MAKE_OPAQUE(std::vector<giraffe::SupportDef>)
PYBIND11_MAKE_OPAQUE(std::vector<giraffe::LoadDef>)

namespace granular_rods {

namespace py = pybind11;

// A numpy array over `rows` x `columns` doubles at `data` (rows `row_stride` bytes apart),
// without copy: its base is `owner`, which keeps the memory alive (owndata False). Read-only
// unless `writable`. columns 0: one dimension.
py::array view(const double* data, py::ssize_t rows, py::ssize_t columns, py::ssize_t row_stride,
               py::handle owner, bool writable = false);
// The same over an array of 3-vectors, (N, 3).
py::array vec3_view(const std::vector<Eigen::Vector3d>& v, py::handle owner, bool writable = false);
// The same over an array of doubles, (N,).
py::array scalar_view(const std::vector<double>& v, py::handle owner);

// granular_rods.CaseError (a ValueError with .pointer and .file), granular_rods.RunFailure (a
// RuntimeError), and the translation of the C++ libraries' input, run and output errors.
void register_errors(py::module_& m);
// Raises CaseError: `message` as the executables print it after "error: ".
[[noreturn]] void raise_case_error(const std::string& message, const std::string& pointer,
                                   const std::string& file);

void register_case(py::module_& m);
void register_simulation(py::module_& m);
void register_psy(py::module_& m);      // granular_rods.psy
void register_giraffe(py::module_& m);  // granular_rods.giraffe

}  // namespace granular_rods
