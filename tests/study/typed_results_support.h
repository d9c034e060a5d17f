#pragma once
// Helpers of the tests that check a study kind's ToJson(<Kind>StudyResults) against a typed
// value built by hand: the JSON as results.json holds it, and an object's keys.

#include <nlohmann/json.hpp>
#include <set>
#include <string>

namespace design::testing {

/// `j` as written to and read back from results.json (NaN and ±inf become null there).
inline nlohmann::json AsWritten(const nlohmann::json& j) { return nlohmann::json::parse(j.dump()); }

/// The keys of object `j`.
inline std::set<std::string> Keys(const nlohmann::json& j) {
  std::set<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.insert(it.key());
  return keys;
}

}  // namespace design::testing
