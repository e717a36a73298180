#pragma once
// granular_rods.Case: a case file's JSON as the executables read it (overrides applied), checked
// once when it is made, so that a bad case fails where it is loaded.
#include <string>

#include <pybind11/pybind11.h>

#include "io/json_input.hpp"

namespace granular_rods {

struct Case {
  std::string json;  // the document, compact
  std::string file;  // its name in messages and in the result file (the path it was loaded from)

  // A fresh document of the case for a reader (which marks the keys it reads).
  io::Document document() const { return io::Document::from_text(json, file); }
};

// The case of `doc` with `overrides` (a dict of JSON pointer -> value, or None) applied as
// --set applies them, checked: CaseError when bad.
Case make_case(io::Document doc, const pybind11::object& overrides);

}  // namespace granular_rods
