#pragma once
// Reading case files: every value is fetched through a `JsonNode`, which knows its JSON pointer
// and throws `CaseError` naming the file, the pointer, what was expected and what was found.
// Every key that is read is recorded; `reject_unread_keys()` (case_keys.hpp) then reports the first
// key no reader asked for, so a typo is never silently ignored.
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/errors.hpp"
#include "psy/vec.hpp"

namespace io {

using Json = nlohmann::json;


// Short description of a JSON value for messages: `-3`, `"steel"`, `an object`, ...
std::string describe(const Json& value);

// Escapes a key for use in a JSON pointer (RFC 6901: "~" -> "~0", "/" -> "~1").
std::string pointer_token(const std::string& key);

class Document;

// Size limits of case values (cases/README.md, "Limits"). Coordinates: positions, wall points and
// corners, rod nodes, motion amplitudes, whose squares and sums must stay far inside a double
// and whose ratios to a grain's radius (cells, elements) inside an index: 1000 km.
// Accelerations (gravity): 1e5 g, beyond any centrifuge.
inline constexpr double kMaxCoordinate = 1e6;    // [m]
inline constexpr double kMaxAcceleration = 1e6;  // [m/s^2]
// A case file: the largest shipped one (a sieve) is 0.3 MiB; 64 MiB parse in about a second.
inline constexpr double kMaxCaseFileBytes = 64.0 * 1024 * 1024;

class JsonNode {
 public:
  JsonNode(const Json& value, std::string pointer, Document& document);

  const std::string& pointer() const { return pointer_; }
  const Json& raw() const { return *value_; }
  Document& document() const { return *document_; }

  bool is_object() const { return value_->is_object(); }
  bool is_array() const { return value_->is_array(); }
  bool is_string() const { return value_->is_string(); }
  bool is_number() const { return value_->is_number(); }

  // Object access. `at` requires the key; `find` returns nothing when it is absent.
  bool has(const std::string& key) const;
  JsonNode at(const std::string& key) const;
  std::optional<JsonNode> find(const std::string& key) const;
  std::vector<std::string> keys() const;     // of an object, in file order (all marked read)
  std::vector<JsonNode> items() const;       // of an array (marks the array read)
  std::vector<JsonNode> items(std::size_t min_count) const;

  // Scalars.
  double number() const;                    // any finite number
  double positive() const;                  // > 0
  double non_negative() const;              // >= 0
  double in_range(double lo, double hi) const;  // lo <= x <= hi
  int integer() const;
  int positive_integer() const;
  int non_negative_integer() const;
  bool boolean() const;
  std::string string() const;
  std::string one_of(const std::vector<std::string>& choices) const;
  psy::Vec3 vec3() const;                        // [x, y, z] of finite numbers
  psy::Vec3 position() const;                    // vec3, each coordinate within kMaxCoordinate [m]
  psy::Vec3 acceleration() const;                // vec3, each component within kMaxAcceleration
  psy::Vec3 unit_vec3() const;                   // non-zero, normalised

  // Optional fields with defaults: the member at `key` read by `read`, or `fallback` if absent.
  template <class T>
  T read_or(const std::string& key, T (JsonNode::*read)() const, const T& fallback) const {
    const std::optional<JsonNode> n = find(key);
    return n ? ((*n).*read)() : fallback;
  }
  double number_or(const std::string& k, double d) const { return read_or(k, &JsonNode::number, d); }
  double positive_or(const std::string& k, double d) const { return read_or(k, &JsonNode::positive, d); }
  double non_negative_or(const std::string& k, double d) const { return read_or(k, &JsonNode::non_negative, d); }
  int positive_integer_or(const std::string& k, int d) const { return read_or(k, &JsonNode::positive_integer, d); }
  bool boolean_or(const std::string& k, bool d) const { return read_or(k, &JsonNode::boolean, d); }
  std::string string_or(const std::string& k, const std::string& d) const { return read_or(k, &JsonNode::string, d); }
  psy::Vec3 vec3_or(const std::string& k, const psy::Vec3& d) const { return read_or(k, &JsonNode::vec3, d); }
  psy::Vec3 acceleration_or(const std::string& k, const psy::Vec3& d) const { return read_or(k, &JsonNode::acceleration, d); }

  // Throws CaseError at this node: "expected <what>, found <describe(value)>".
  [[noreturn]] void fail_expected(const std::string& what) const;
  // Throws CaseError at this node with a free message.
  [[noreturn]] void fail(const std::string& message) const;

 private:
  void require_object() const;
  const Json* value_;
  std::string pointer_;
  Document* document_;
};

// A parsed case file plus the ledger of keys read from it.
class Document {
 public:
  // Reads and parses `path`; CaseError for a missing, empty or non-JSON file, or a non-object root.
  static Document from_file(const std::string& path);
  // Parses text already in memory; `name` stands for the file in messages.
  static Document from_text(const std::string& text, const std::string& name);

  JsonNode root();
  const Json& json() const { return *json_; }
  Json& mutable_json() { return *json_; }
  const std::string& file() const { return file_; }

  // `--set /time/dt=1e-7`: replaces (or adds) the value at a JSON pointer before reading.
  // The value text is parsed as JSON; if that fails it is taken as a string.
  void apply_override(const std::string& assignment);

  void mark_read(const std::string& pointer) { read_.insert(pointer); }
  // The pointer of the first object key that no reader visited (in file order); nothing when
  // every key was read.
  std::optional<std::string> first_unread_key() const;

 private:
  Document(std::unique_ptr<Json> json, std::string file) : json_(std::move(json)), file_(std::move(file)) {}
  std::unique_ptr<Json> json_;  // owned; JsonNode views point into it
  std::string file_;
  std::set<std::string> read_;
};

}  // namespace io
