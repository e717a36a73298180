#pragma once
// Time histories of loads and prescribed motions (HistoryDef).

#include "giraffe/model_def.hpp"

namespace giraffe {

/// h(t) of a history (see HistoryType for the shapes). Throws on inconsistent parameters.
double evaluate(const HistoryDef& h, double t);
/// Validates the parameters once (strictly increasing table, start <= peak <= end, ...).
void validate(const HistoryDef& h, const char* what);

}  // namespace giraffe
