#pragma once
// Helpers of the typed-results serialisation tests (every study kind's ToJson): the keys of a
// JSON object (so that a test can say which keys a serialised value has, and no others) and a
// value after a round trip through text (where NaN and infinity become null, as in
// results.json).

#include <nlohmann/json.hpp>
#include <set>
#include <string>

namespace design::study::testing {

/// The keys of object `j`.
inline std::set<std::string> Keys(const nlohmann::json& j) {
  std::set<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.insert(it.key());
  return keys;
}

/// `j` as results.json holds it: dumped to text and parsed back.
inline nlohmann::json AsWritten(const nlohmann::json& j) { return nlohmann::json::parse(j.dump()); }

}  // namespace design::study::testing
