// granular_rods.Case: loading (with the --set overrides), from and to Python dicts, checking.
#include "bindings.hpp"
#include "case.hpp"

#include "coupling/case_reader.hpp"
#include "io/case_keys.hpp"
#include "io/scene_reader.hpp"

namespace granular_rods {

namespace {

// Reads every key of the document as the giraffe host does before it builds anything.
Case checked(io::Document doc) {
  const io::RunDef run = io::read_run(doc.root(), doc.file());
  (void)coupling::read_case(doc.root(), run);
  io::reject_unread_keys(doc);
  return {doc.json().dump(), doc.file()};
}

std::string json_text(const py::handle& value) {
  return py::module_::import("json").attr("dumps")(value).cast<std::string>();
}

Case load(const std::string& path, const py::object& overrides) {
  return make_case(io::Document::from_file(path), overrides);
}

Case from_dict(const py::dict& d, const std::string& name) {
  return checked(io::Document::from_text(json_text(d), name));
}

}  // namespace

Case make_case(io::Document doc, const py::object& overrides) {
  if (!overrides.is_none())
    for (const auto& [pointer, value] : overrides.cast<py::dict>())
      doc.apply_override(pointer.cast<std::string>() + "=" + json_text(value));
  return checked(std::move(doc));
}

void register_case(py::module_& m) {
  py::class_<Case>(m, "Case",
                   "A case: the JSON of a case file (cases/README.md), checked as the executables "
                   "check it. A bad one raises CaseError naming its JSON pointer.")
      .def_static("load", &load, py::arg("path"), py::arg("set") = py::none(),
                  "Reads the case file at `path`; `set` maps JSON pointers to values, as the "
                  "executables' --set POINTER=VALUE, e.g. {\"/time/end\": 0.01}.")
      .def_static("from_dict", &from_dict, py::arg("d"), py::arg("name") = "<dict>",
                  "A case given as a Python dict (the JSON's structure); `name` stands for the "
                  "file in messages.")
      .def("to_dict", [](const Case& c) { return py::module_::import("json").attr("loads")(c.json); },
           "The case as a new Python dict (changing it leaves the case as it is).")
      .def_readonly("file", &Case::file, "The case's name in messages and result files.")
      .def("__repr__", [](const Case& c) { return "granular_rods.Case('" + c.file + "')"; });
}

}  // namespace granular_rods
