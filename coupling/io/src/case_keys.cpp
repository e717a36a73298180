#include "io/case_keys.hpp"

#include <algorithm>
#include <set>
#include <vector>

#include "case_schema.hpp"

namespace io {

namespace {

void collect_properties(const Json& schema, std::set<std::string>& out) {
  if (schema.is_object()) {
    if (auto p = schema.find("properties"); p != schema.end() && p->is_object())
      for (auto it = p->begin(); it != p->end(); ++it) out.insert(it.key());
    for (const Json& v : schema) collect_properties(v, out);
  } else if (schema.is_array()) {
    for (const Json& v : schema) collect_properties(v, out);
  }
}

const std::set<std::string>& known_keys() {
  static const std::set<std::string> keys = [] {
    std::set<std::string> k;
    collect_properties(Json::parse(kCaseSchemaText), k);
    return k;
  }();
  return keys;
}

// Optimal string alignment distance (Damerau 1964, restricted): Levenshtein's recurrence plus
// d[i][j] = d[i-2][j-2] + 1 for two neighbours swapped.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// Deeper than this, a case holds no keys of the format (its deepest objects sit at depth 8):
// arrays nested deeper are not searched (nor is the stack spent on them).
constexpr int kDeepestKey = 32;

void find_unknown(const Json& v, const std::string& pointer, std::optional<std::string>& first, int depth = 0) {
  if (first || depth > kDeepestKey) return;
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end() && !first; ++it) {
      const std::string p = pointer + "/" + pointer_token(it.key());
      if (pointer == "/materials") {  // the user's names; their members are keys again
        find_unknown(it.value(), p, first, depth + 1);
      } else if (!known_keys().count(it.key())) {
        first = p;
      } else {
        find_unknown(it.value(), p, first, depth + 1);
      }
    }
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size() && !first; ++i)
      find_unknown(v[i], pointer + "/" + std::to_string(i), first, depth + 1);
  }
}

}  // namespace

std::optional<std::string> nearest_known_key(const std::string& key) {
  if (key.size() > 64) return std::nullopt;
  const std::size_t most = key.size() <= 4 ? 1 : 2;
  std::optional<std::string> best;
  std::size_t best_distance = most + 1;
  for (const std::string& k : known_keys()) {
    const std::size_t d = edit_distance(key, k);
    if (d < best_distance) best = k, best_distance = d;
  }
  return best;
}

std::optional<std::string> first_unknown_key(const Json& doc) {
  std::optional<std::string> first;
  find_unknown(doc, "", first);
  return first;
}

std::string unknown_key_message(const std::string& key) {
  const std::optional<std::string> near = nearest_known_key(key);
  return "unknown key \"" + key + "\" (not part of the case format; see cases/schema.json" +
         (near ? "; did you mean \"" + *near + "\"?" : std::string()) + ")";
}

void reject_unread_keys(const Document& document) {
  const std::optional<std::string> first = document.first_unread_key();
  if (!first) return;
  throw CaseError(document.file(), *first, unknown_key_message(first->substr(first->rfind('/') + 1)));
}

}  // namespace io
