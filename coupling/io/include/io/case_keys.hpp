#pragma once
// The keys of the case format (every property name of cases/schema.json) for messages about
// misspelt keys: the nearest known key of an unknown one, and the first key of a case that the
// format has nowhere (reported before, or together with, a required key it may stand for).
#include <optional>
#include <string>

#include "io/json_input.hpp"

namespace io {

// The known key nearest to `key` by edit distance (insertions, deletions, substitutions and
// swaps of neighbours, each 1), when at most 1 for keys up to 4 characters and 2 beyond;
// nothing otherwise.
std::optional<std::string> nearest_known_key(const std::string& key);

// The pointer of the first key of `doc` (in file order, depth first) that is no key of the case
// format anywhere; the names under /materials are the user's and not looked at.
std::optional<std::string> first_unknown_key(const Json& doc);

// `unknown key "gravty" (not part of the case format; see cases/schema.json; did you mean
// "gravity"?)` for the key `key`.
std::string unknown_key_message(const std::string& key);

// Throws CaseError at the first key of `document` that no reader visited, with
// unknown_key_message (readers call it once they have read the case).
void reject_unread_keys(const Document& document);

}  // namespace io
