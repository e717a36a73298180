// The module's exceptions: the executables' exit statuses as Python errors. A bad case (exit
// status 2) is CaseError, a ValueError naming the JSON pointer; a run that cannot go on (1) is
// RunFailure; a result file that cannot be written (3) is OSError.
#include "bindings.hpp"

#include <filesystem>

#include "io/checkpoint_file.hpp"
#include "io/json_input.hpp"
#include "io/result_file.hpp"
#include "io/run_loop.hpp"

namespace granular_rods {

namespace {

py::handle case_error_type, run_failure_type;

void set_case_error(const std::string& message, const std::string& pointer, const std::string& file) {
  py::object error = py::reinterpret_borrow<py::object>(case_error_type)(message);
  error.attr("pointer") = pointer;
  error.attr("file") = file;
  PyErr_SetObject(case_error_type.ptr(), error.ptr());
}

}  // namespace

void raise_case_error(const std::string& message, const std::string& pointer, const std::string& file) {
  set_case_error(message, pointer, file);
  throw py::error_already_set();
}

void register_errors(py::module_& m) {
  case_error_type = PyErr_NewExceptionWithDoc(
      "granular_rods.CaseError",
      "A case that cannot be run (the executables' exit status 2). str() is the executables' "
      "message, \"FILE: POINTER: what was expected, what was found\"; .pointer is the JSON "
      "pointer it names (\"\" where none), .file the case's name.",
      PyExc_ValueError, nullptr);
  run_failure_type = PyErr_NewExceptionWithDoc(
      "granular_rods.RunFailure",
      "A run that cannot go on (the executables' exit status 1): a divergence, a step that would "
      "not converge, an energy blow-up. The message names the step, the time and what failed; "
      "the frames written are kept and the result file is closed with status \"stopped\".",
      PyExc_RuntimeError, nullptr);
  py::setattr(case_error_type, "pointer", py::str(""));
  py::setattr(case_error_type, "file", py::str(""));
  m.add_object("CaseError", case_error_type);
  m.add_object("RunFailure", run_failure_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const io::CaseError& e) {
      set_case_error(e.what(), e.pointer(), e.file());
    } catch (const io::InputError& e) {  // a result file that cannot be continued
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const io::RunFailure& e) {
      PyErr_SetString(run_failure_type.ptr(), e.what());
    } catch (const io::OutputError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const std::filesystem::filesystem_error& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
}

}  // namespace granular_rods
