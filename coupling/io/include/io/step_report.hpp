#pragma once
// The block printed before the first step: every limit of the run's step (step_limits.hpp) with
// dt's ratio to it, a WARNING line for each exceeded stability limit, and the energy guard's
// line. The limits are also stored as the root attribute "step_limits" (JSON: key, name,
// limit, unit, value, ratio, stability) for the scripts (scripts/runlib.py).
#include <ostream>
#include <string>
#include <vector>

#include "io/energy_guard.hpp"
#include "io/result_file.hpp"
#include "psy/step_limits.hpp"

namespace io {

void print_step_report(std::ostream& out, const std::vector<psy::StepLimit>& limits,
                       const EnergyGuard& guard);

std::string step_limits_json(const std::vector<psy::StepLimit>& limits);

}  // namespace io
