#include "io/json_input.hpp"


#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace io {

std::string describe(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return v.get<bool>() ? "true" : "false";
    case Json::value_t::string: {
      std::string s = v.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 37) + "...";
      return "\"" + s + "\"";
    }
    case Json::value_t::array: return "an array of " + std::to_string(v.size());
    case Json::value_t::object: return "an object";
    case Json::value_t::number_float: {
      const double x = v.get<double>();
      if (!std::isfinite(x)) return std::isnan(x) ? "NaN" : "an infinite number";
      std::ostringstream out;
      out << x;
      return out.str();
    }
    default: return v.dump();
  }
}

namespace {


}  // namespace


std::string pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

JsonNode::JsonNode(const Json& value, std::string pointer, Document& document)
    : value_(&value), pointer_(std::move(pointer)), document_(&document) {}

void JsonNode::fail_expected(const std::string& what) const {
  throw CaseError(document_->file(), pointer_, "expected " + what + ", found " + describe(*value_));
}

void JsonNode::fail(const std::string& message) const {
  throw CaseError(document_->file(), pointer_, message);
}

void JsonNode::require_object() const {
  if (!value_->is_object()) fail_expected("an object");
}

bool JsonNode::has(const std::string& key) const {
  require_object();
  return value_->contains(key);
}

JsonNode JsonNode::at(const std::string& key) const {
  require_object();
  auto it = value_->find(key);
  if (it == value_->end()) fail("missing required key \"" + key + "\"");
  std::string p = pointer_ + "/" + pointer_token(key);
  document_->mark_read(p);
  return JsonNode(*it, std::move(p), *document_);
}

std::optional<JsonNode> JsonNode::find(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return at(key);
}

std::vector<std::string> JsonNode::keys() const {
  require_object();
  std::vector<std::string> out;
  for (auto it = value_->begin(); it != value_->end(); ++it) {
    document_->mark_read(pointer_ + "/" + pointer_token(it.key()));
    out.push_back(it.key());
  }
  return out;
}

std::vector<JsonNode> JsonNode::items() const { return items(0); }

std::vector<JsonNode> JsonNode::items(std::size_t min_count) const {
  if (!value_->is_array()) fail_expected("an array");
  if (value_->size() < min_count)
    fail_expected("an array of at least " + std::to_string(min_count) + " entries");
  std::vector<JsonNode> out;
  for (std::size_t i = 0; i < value_->size(); ++i)
    out.emplace_back((*value_)[i], pointer_ + "/" + std::to_string(i), *document_);
  return out;
}

double JsonNode::number() const {
  if (!value_->is_number()) fail_expected("a number");
  const double x = value_->get<double>();
  if (!std::isfinite(x)) fail_expected("a finite number");
  return x;
}

double JsonNode::positive() const {
  if (!value_->is_number() || !(value_->get<double>() > 0.0) ||
      !std::isfinite(value_->get<double>()))
    fail_expected("a positive number");
  return value_->get<double>();
}

double JsonNode::non_negative() const {
  if (!value_->is_number() || !(value_->get<double>() >= 0.0) ||
      !std::isfinite(value_->get<double>()))
    fail_expected("a number >= 0");
  return value_->get<double>();
}

double JsonNode::in_range(double lo, double hi) const {
  const double x = value_->is_number() ? value_->get<double>() : NAN;
  if (!(x >= lo && x <= hi)) {
    std::ostringstream what;
    what << "a number in [" << lo << ", " << hi << "]";
    fail_expected(what.str());
  }
  return x;
}

int JsonNode::integer() const {
  if (!value_->is_number_integer()) fail_expected("an integer");
  const auto v = value_->get<long long>();
  if (v < -2147483647LL || v > 2147483647LL) fail_expected("an integer of at most 2^31");
  return static_cast<int>(v);
}

int JsonNode::positive_integer() const {
  if (!value_->is_number_integer() || value_->get<long long>() <= 0 ||
      value_->get<long long>() > 2147483647LL)
    fail_expected("a positive integer");
  return static_cast<int>(value_->get<long long>());
}

int JsonNode::non_negative_integer() const {
  if (!value_->is_number_integer() || value_->get<long long>() < 0 ||
      value_->get<long long>() > 2147483647LL)
    fail_expected("an integer >= 0");
  return static_cast<int>(value_->get<long long>());
}

bool JsonNode::boolean() const {
  if (!value_->is_boolean()) fail_expected("true or false");
  return value_->get<bool>();
}

std::string JsonNode::string() const {
  if (!value_->is_string()) fail_expected("a string");
  return value_->get<std::string>();
}

std::string JsonNode::one_of(const std::vector<std::string>& choices) const {
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i)
    list += (i ? (i + 1 == choices.size() ? " or \"" : ", \"") : "\"") + choices[i] + "\"";
  if (!value_->is_string()) fail_expected(list);
  const std::string s = value_->get<std::string>();
  for (const auto& c : choices)
    if (s == c) return s;
  fail_expected(list);
}

psy::Vec3 JsonNode::vec3() const {
  if (!value_->is_array() || value_->size() != 3) fail_expected("an array of 3 numbers");
  psy::Vec3 v;
  for (int k = 0; k < 3; ++k) {
    const Json& c = (*value_)[k];
    if (!c.is_number() || !std::isfinite(c.get<double>()))
      JsonNode(c, pointer_ + "/" + std::to_string(k), *document_).fail_expected("a finite number");
    v[k] = c.get<double>();
  }
  return v;
}

namespace {

// `v` read at `node`, each component within +-bound; CaseError at the first beyond it.
psy::Vec3 within(const JsonNode& node, psy::Vec3 v, double bound, const std::string& what) {
  for (int k = 0; k < 3; ++k)
    if (!(std::abs(v[k]) <= bound)) {
      std::ostringstream expected;
      expected << what << " within +-" << bound << " (cases/README.md, \"Limits\")";
      JsonNode(node.raw()[static_cast<std::size_t>(k)], node.pointer() + "/" + std::to_string(k), node.document())
          .fail_expected(expected.str());
    }
  return v;
}

}  // namespace

psy::Vec3 JsonNode::position() const { return within(*this, vec3(), kMaxCoordinate, "a coordinate [m]"); }

psy::Vec3 JsonNode::acceleration() const {
  return within(*this, vec3(), kMaxAcceleration, "an acceleration [m/s^2]");
}

psy::Vec3 JsonNode::unit_vec3() const {
  const psy::Vec3 v = vec3();
  const double scale = v.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) fail_expected("a non-zero vector");
  const double norm = v.norm();
  // |v| of [0, 0, 1e300] overflows (of [0, 0, 1e-300] underflows): scaled first.
  return norm > 0.0 && std::isfinite(norm) ? psy::Vec3(v / norm) : (v / scale).normalized();
}


namespace {

// "line L, column C" of a byte offset in text.
std::string text_position(const std::string& text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

void collect_unread(const Json& v, const std::string& pointer, const std::set<std::string>& read,
                    std::string& first) {
  if (!first.empty()) return;
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end() && first.empty(); ++it) {
      const std::string p = pointer + "/" + pointer_token(it.key());
      if (!read.count(p)) first = p;
      else collect_unread(it.value(), p, read, first);
    }
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size() && first.empty(); ++i)
      collect_unread(v[i], pointer + "/" + std::to_string(i), read, first);
  }
}

struct DuplicateKey {
  std::string pointer, key;
};

// Follows the parser's events (nlohmann keeps the last of repeated keys silently) and throws
// DuplicateKey, with the JSON pointer of the repeated key, on the second occurrence.
class DuplicateKeyFinder {
 public:
  bool see(Json::parse_event_t event, const Json& parsed) {
    using E = Json::parse_event_t;
    switch (event) {
      case E::object_start: enter(true); break;
      case E::array_start: enter(false); break;
      case E::object_end:
      case E::array_end: frames_.pop_back(); break;
      case E::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second) throw DuplicateKey{pointer(), f.key};
        break;
      }
      case E::value: element(); break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object = false;
    std::set<std::string> keys;
    std::string key;   // object: the key being read
    long index = -1;   // array: the element being read
  };
  void element() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
  }
  void enter(bool object) {
    element();
    frames_.push_back({object, {}, {}, -1});
  }
  std::string pointer() const {
    std::string p;
    for (const Frame& f : frames_)
      p += "/" + (f.object ? pointer_token(f.key) : std::to_string(f.index));
    return p;
  }
  std::vector<Frame> frames_;
};

}  // namespace

Document Document::from_text(const std::string& text, const std::string& name) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw CaseError(name, "", "expected a JSON object, found an empty file");
  auto json = std::make_unique<Json>();
  DuplicateKeyFinder duplicates;
  try {
    *json = Json::parse(text, [&](int, Json::parse_event_t event, Json& parsed) {
      return duplicates.see(event, parsed);
    });
  } catch (const DuplicateKey& d) {
    throw CaseError(name, d.pointer,
                    "duplicate key \"" + d.key + "\" (a key may appear once per object; the case would " +
                        "silently keep the last value)");
  } catch (const Json::parse_error& e) {
    throw CaseError(name, "",
                    "expected valid JSON, found a syntax error at " + text_position(text, e.byte ? e.byte - 1 : 0) +
                        " (JSON allows no comments, trailing commas, NaN or Infinity)");
  } catch (const Json::out_of_range& e) {  // 406: a literal such as 1e999
    const std::string what = e.what();
    const auto quote = what.find('\'');
    throw CaseError(name, "",
                    "expected finite numbers, found one beyond the range of a double" +
                        (quote == std::string::npos ? std::string() : " (" + what.substr(quote) + ")"));
  }
  Document doc(std::move(json), name);
  if (!doc.json_->is_object()) doc.root().fail_expected("a JSON object at the top level");
  return doc;
}

Document Document::from_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw CaseError(path, "", "cannot open the file for reading");
  const auto bytes = static_cast<double>(in.tellg());
  if (bytes > kMaxCaseFileBytes) {
    std::ostringstream what;
    what << "a case file of " << bytes / (1024.0 * 1024.0) << " MiB, above the limit of "
         << kMaxCaseFileBytes / (1024.0 * 1024.0) << " MiB (cases/README.md, \"Limits\")";
    throw CaseError(path, "", what.str());
  }
  in.seekg(0);
  std::ostringstream text;
  text << in.rdbuf();
  return from_text(text.str(), path);
}

JsonNode Document::root() { return JsonNode(*json_, "", *this); }

void Document::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || assignment.empty() || assignment[0] != '/')
    throw CaseError(file_, "", "--set expects /json/pointer=value, found \"" + assignment + "\"");
  const std::string pointer = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  Json value;
  try {
    value = Json::parse(text);
  } catch (const Json::parse_error&) {
    value = text;
  }
  try {
    (*json_)[Json::json_pointer(pointer)] = value;
  } catch (const Json::exception& e) {
    throw CaseError(file_, pointer, std::string("--set cannot place a value here (") + e.what() + ")");
  }
}

std::optional<std::string> Document::first_unread_key() const {
  std::string first;
  collect_unread(*json_, "", read_, first);
  if (first.empty()) return std::nullopt;
  return first;
}

}  // namespace io
