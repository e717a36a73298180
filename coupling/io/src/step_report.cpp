#include "io/step_report.hpp"

#include <nlohmann/json.hpp>

namespace io {

void print_step_report(std::ostream& out, const std::vector<psy::StepLimit>& limits,
                       const EnergyGuard& guard) {
  for (const psy::StepLimit& l : limits) out << "stability: " << describe(l) << "\n";
  for (const psy::StepLimit& l : limits)
    if (l.exceeded()) out << "stability: WARNING: " << warning(l) << "\n";
  out << "stability: " << guard.describe() << "\n";
}

std::string step_limits_json(const std::vector<psy::StepLimit>& limits) {
  nlohmann::json a = nlohmann::json::array();
  for (const psy::StepLimit& l : limits)
    a.push_back({{"key", l.key}, {"name", l.name}, {"limit", l.limit}, {"unit", l.unit},
                 {"value", l.value}, {"ratio", l.ratio()}, {"stability", l.stability}});
  return a.dump();
}

}  // namespace io
