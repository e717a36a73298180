#include "io/case_difference.hpp"

namespace io {

namespace {

// A value in one line, numbers in their shortest exact form (nlohmann's dump); long ones cut.
std::string shown(const Json& doc, const std::string& pointer) {
  const Json::json_pointer at(pointer);
  if (!doc.contains(at)) return "absent";
  std::string text = doc.at(at).dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

}  // namespace

std::string case_differences(const Json& recorded, const Json& now, std::size_t most) {
  const Json patch = Json::diff(recorded, now);
  std::string out;
  std::size_t listed = 0;
  for (const Json& op : patch) {
    if (listed == most) {
      out += ", and " + std::to_string(patch.size() - most) + " more";
      break;
    }
    const std::string pointer = op.at("path").get<std::string>();
    out += (listed++ ? ", " : "") + pointer + " (" + shown(recorded, pointer) + " in the file, " +
           shown(now, pointer) + " now)";
  }
  return out;
}

}  // namespace io
