#pragma once
// Time histories of loads and prescribed motions (HistoryDef).

#include "giraffe/model_def.hpp"

#include <string>

namespace giraffe {

/// h(t) of a history (see HistoryType for the shapes). Throws on inconsistent parameters.
double evaluate(const HistoryDef& h, double t);
/// h, dh/dt and d2h/dt2 at t. Piecewise-linear shapes (ramp, triangle, table) take the slope of
/// the segment ending at t (left derivative) and no second derivative: their velocity jumps at a
/// breakpoint, an impulse no force reports (RodModel::rigid).
struct HistoryRates {
  double value = 0.0, rate = 0.0, second = 0.0;
};
HistoryRates evaluate_rates(const HistoryDef& h, double t);
/// Whether two histories are the same definition (type and every parameter).
bool same_history(const HistoryDef& a, const HistoryDef& b);
/// The history as a formula for set-up lines, e.g. "sin(2 pi 4 t)", "ramp(0 s .. 1 s)".
std::string history_text(const HistoryDef& h);
/// Validates the parameters once (strictly increasing table, start <= peak <= end, ...).
void validate(const HistoryDef& h, const char* what);

}  // namespace giraffe
