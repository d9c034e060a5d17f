#pragma once
// A seeded mutation fuzz of the shipped study files through the `design validate` path: every
// mutant must be accepted or refused with a StudyFileError that names file and line; nothing
// may crash, hang or throw anything else. The mutations are the hostile edits that found the
// defects of issue 16 (extreme numbers, wrong types, NUL bytes, huge strings, lost or doubled
// lines, cut files, emptied tables, flipped table headers, hostile values inside inline tables
// and arrays, duplicated and unknown keys).
//
// An accepted mutant must also not change the model silently (SilentChange): every key of the
// merged file was read by the kind's reader (StudyInput::UnreadKeys), a file that means something
// else gives other values read (AsSI), and a driveline keeps as many segments, bearings, disks,
// AMBs, ... as the file has entries.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "design/study/amb_input.h"
#include "design/study/runner.h"
#include "design/study/study_kind.h"

namespace design::study::testing {

namespace fuzz {

namespace fs = std::filesystem;

inline std::string ReadText(const fs::path& p) {
  std::ifstream is(p, std::ios::binary);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

inline void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) lines.push_back(l);
  return lines;
}

inline std::string Join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// Values a hostile user (or a slip) puts where a value belongs.
inline const std::vector<std::string>& HostileValues() {
  static const std::vector<std::string> v = {"0",
                                             "-1",
                                             "1e-320",
                                             "-1e-320",
                                             "1e-20",
                                             "1e308",
                                             "-1e308",
                                             "nan",
                                             "inf",
                                             "-inf",
                                             "9223372036854775807",
                                             "-9223372036854775808",
                                             "9.2e18",
                                             "0.5",
                                             "3",
                                             "\"\"",
                                             "[]",
                                             "[[]]",
                                             "[[1, 2], [3]]",
                                             "{}",
                                             "true",
                                             "\"x\"",
                                             "[1e308, -1e308]",
                                             "\"a\\u0000b\"",
                                             "\"" + std::string(5000, 'z') + "\"",
                                             "[\"" + std::string(300, 'q') + "\"]",
                                             "{ from = 1e-320, to = 1, count = 3 }",
                                             "{ from = 0, to = 1, count = 100000000 }"};
  return v;
}

// One mutant of `text`, drawn by `rng`.
inline std::string Mutate(const std::string& text, std::mt19937_64& rng) {
  std::vector<std::string> lines = Lines(text);
  if (lines.empty()) return text;
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
  // Lines that assign a value: the interesting targets.
  std::vector<std::size_t> assignments;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto eq = lines[i].find(" = ");
    if (eq != std::string::npos && lines[i][0] != '#') assignments.push_back(i);
  }
  // Table headers ([a.b] and [[a.b]]) and assignments whose value is an inline table or array.
  std::vector<std::size_t> headers, composites;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!lines[i].empty() && lines[i][0] == '[') headers.push_back(i);
  }
  for (std::size_t i : assignments) {
    const std::size_t eq = lines[i].find(" = ");
    const std::size_t open = lines[i].find_first_of("{[", eq);
    if (open != std::string::npos && lines[i].find_first_of(",=", open + 1) != std::string::npos)
      composites.push_back(i);
  }
  const std::size_t kind = pick(16);
  if (kind >= 10 && kind <= 11 && headers.empty()) return Join(lines);
  if (kind >= 12 && kind <= 13 && composites.empty()) return Join(lines);
  if (kind == 10) {
    // Empty a table: keep its header, drop its keys (required keys go missing; the refusal must
    // name the table's line).
    const std::size_t h = headers[pick(headers.size())];
    std::size_t end = h + 1;
    while (end < lines.size() && (lines[end].empty() || lines[end][0] != '[')) ++end;
    lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(h + 1),
                lines.begin() + static_cast<std::ptrdiff_t>(end));
    return Join(lines);
  }
  if (kind == 11) {
    // A table where an array of tables belongs, or the other way round.
    std::string& l = lines[headers[pick(headers.size())]];
    const std::size_t close = l.find(']');
    if (l.rfind("[[", 0) == 0) {
      l = l.substr(1, l.find("]]") == std::string::npos ? l.size() - 1 : l.find("]]"));
    } else if (close != std::string::npos) {
      l = "[" + l.substr(0, close + 1) + "]";
    }
    return Join(lines);
  }
  if (kind == 12 || kind == 13) {
    // Inside an inline table or array: a hostile value for one entry (kind 12), or one entry
    // dropped (kind 13: a required key of an inline table goes missing).
    std::string& l = lines[composites[pick(composites.size())]];
    const std::size_t open = l.find_first_of("{[", l.find(" = ") + 3);
    std::vector<std::size_t> starts;  // entry starts: after the bracket and after each comma
    starts.push_back(open + 1);
    for (std::size_t k = open + 1; k < l.size(); ++k) {
      if (l[k] == ',') starts.push_back(k + 1);
    }
    const std::size_t from = starts[pick(starts.size())];
    std::size_t to = l.find_first_of(",}]", from);
    if (to == std::string::npos) to = l.size();
    std::string entry = l.substr(from, to - from);
    if (kind == 12) {
      const std::size_t eq = entry.find('=');
      const std::string& v = HostileValues()[pick(HostileValues().size())];
      entry = eq == std::string::npos ? " " + v : entry.substr(0, eq + 1) + " " + v;
      l = l.substr(0, from) + entry + l.substr(to);
    } else {
      // Drop the entry with its comma (before it if it is the last one).
      if (to < l.size() && l[to] == ',') {
        l.erase(from, to + 1 - from);
      } else if (from > open + 1) {
        l.erase(from - 1, to - from + 1);
      } else {
        l.erase(from, to - from);
      }
    }
    return Join(lines);
  }
  if (kind == 14 && !assignments.empty()) {
    // The same key twice in a table, with another value.
    const std::size_t i = assignments[pick(assignments.size())];
    const auto eq = lines[i].find(" = ");
    lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i + 1),
                 lines[i].substr(0, eq + 3) + HostileValues()[pick(HostileValues().size())]);
    return Join(lines);
  }
  if (kind == 15) {
    // A key no reader knows, at the top or in a table.
    const std::size_t at = headers.empty() ? 0 : headers[pick(headers.size())] + 1;
    lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(std::min(at, lines.size())),
                 "surplus_key_m = 1");
    return Join(lines);
  }
  if (kind <= 4 && !assignments.empty()) {
    // Replace a value (half of all mutants): the kind of edit that found most defects.
    const std::size_t i = assignments[pick(assignments.size())];
    const auto eq = lines[i].find(" = ");
    lines[i] = lines[i].substr(0, eq + 3) + HostileValues()[pick(HostileValues().size())];
  } else if (kind == 5 && !assignments.empty()) {
    // Scale or negate every number on a line.
    const std::size_t i = assignments[pick(assignments.size())];
    const char* factor[] = {"e6", "e-6", "e300", "e-300"};
    std::string out;
    const std::string& l = lines[i];
    const auto eq = l.find(" = ");
    out = l.substr(0, eq + 3);
    const std::string f = factor[pick(4)];
    for (std::size_t k = eq + 3; k < l.size(); ++k) {
      out += l[k];
      const bool digit = std::isdigit(static_cast<unsigned char>(l[k]));
      const bool next_digit =
          k + 1 < l.size() && (std::isdigit(static_cast<unsigned char>(l[k + 1])) ||
                               l[k + 1] == '.' || l[k + 1] == 'e');
      if (digit && !next_digit && l.find('"') == std::string::npos) out += f;
    }
    lines[i] = out;
  } else if (kind == 6) {
    lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(pick(lines.size())));
  } else if (kind == 7) {
    const std::size_t i = pick(lines.size());
    lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
  } else if (kind == 8 && !assignments.empty()) {
    // Misspell a key.
    const std::size_t i = assignments[pick(assignments.size())];
    lines[i] = "x" + lines[i];
  } else {
    // Cut the file, or put a random byte anywhere.
    std::string t = Join(lines);
    const std::size_t at = pick(t.size());
    if (rng() % 2) return t.substr(0, at);
    t.insert(t.begin() + static_cast<std::ptrdiff_t>(at), static_cast<char>(rng() % 256));
    return t;
  }
  return Join(lines);
}

// What an accepted file makes of the model, cheaply: the keys no reader read, the document as
// given (numbers as doubles: 0 and 0.0 mean the same), the values read in SI, and for a file with
// a driveline the AMB reader takes, how many entries each array of [driveline] has and how many
// of each kind the structural model got.
struct Reading {
  std::vector<std::string> unread;
  std::optional<nlohmann::json> given;  // nullopt when the document has no JSON form
  nlohmann::json si;
  std::vector<std::size_t> given_counts;  // entries of each array of tables in [driveline]
  std::vector<std::size_t> model_counts;  // segments, couplings, ..., AMBs; empty: no driveline
};

inline nlohmann::json NumbersAsDoubles(const nlohmann::json& j) {
  if (j.is_number()) {
    // Below 1e-290 a value is 0 in SI after any unit factor down to 1e-12 (1e-320 µm² is 0 m²):
    // such an edit cannot reach a model, and is no silent change.
    const double x = j.get<double>();
    return nlohmann::json(std::abs(x) < 1e-290 ? 0.0 : x);
  }
  if (j.is_array() || j.is_object()) {
    nlohmann::json out = j;
    for (auto& [k, v] : out.items()) v = NumbersAsDoubles(v);
    return out;
  }
  return j;
}

inline Reading Read(const ValidatedStudy& v) {
  Reading r;
  r.unread = v.input.UnreadKeys();
  try {
    r.given = NumbersAsDoubles(v.input.AsGiven());
  } catch (const std::exception&) {
  }
  r.si = v.input.AsSI();
  const Table root = v.input.Root();
  if (r.given && r.given->contains("driveline") && (*r.given)["driveline"].is_object()) {
    for (const auto& [k, val] : (*r.given)["driveline"].items()) {
      if (val.is_array() && !val.empty() && val[0].is_object())
        r.given_counts.push_back(val.size());
    }
    try {
      const AmbDrivelineInput d = ReadAmbDriveline(root.Subtable("driveline"));
      const model::RotorSpec& m = d.driveline.spec;
      // Entries the file writes one to one; disks, masses and stations also come from values
      // (an AMB with a rotor mass adds a disk), so they are not counted.
      r.model_counts = {m.segments.size(), m.couplings.size(),   m.bearings.size(),
                        m.dampers.size(),  m.constraints.size(), d.ambs.size()};
    } catch (const std::exception&) {
      // A kind whose [driveline] is not the AMB reader's (its own reader validated it).
    }
  }
  return r;
}

/// "" when the accepted `mutant` reads as the model of `original` should, else what is wrong:
/// a key no reader read (it reaches no model), a document that changed with no value read
/// changed (the edit had no effect), or a driveline array as long as before with a model that
/// has fewer or more entries (an entry dropped or invented).
inline std::string SilentChange(const Reading& original, const Reading& mutant) {
  if (!mutant.unread.empty()) {
    std::string keys;
    for (const auto& k : mutant.unread) keys += "\n  " + k;
    return "accepted with keys no reader read (they reach no model):" + keys;
  }
  if (original.given && mutant.given && original.si == mutant.si) {
    // A key removed may leave the model as it was (its default is the value it had); any other
    // change of the document must change a value read.
    std::string changed;
    for (const auto& op : nlohmann::json::diff(*original.given, *mutant.given)) {
      const std::string path = op["path"].get<std::string>();
      const std::string last = path.substr(path.rfind('/') + 1);
      const bool key_removed =
          op["op"] == "remove" && last.find_first_not_of("0123456789") != std::string::npos;
      if (!key_removed) changed += " " + op["op"].get<std::string>() + " " + path;
    }
    if (!changed.empty()) {
      return "accepted; the file means something else (" + changed.substr(0, 300) +
             " ) but every value read is the same";
    }
  }
  if (!original.model_counts.empty() && mutant.given_counts == original.given_counts &&
      mutant.model_counts != original.model_counts) {
    return "accepted; the driveline's arrays have as many entries as before, its model not";
  }
  if (!original.model_counts.empty() && mutant.model_counts.empty() &&
      mutant.given_counts == original.given_counts) {
    return "accepted by validate, yet its [driveline] no longer reads";
  }
  return "";
}

// The first line where two texts differ, both versions (for failure messages).
inline std::string FirstDifference(const std::string& a, const std::string& b) {
  const auto la = Lines(a), lb = Lines(b);
  for (std::size_t i = 0; i < std::max(la.size(), lb.size()); ++i) {
    const std::string x = i < la.size() ? la[i] : "<none>", y = i < lb.size() ? lb[i] : "<none>";
    if (x != y) {
      return "line " + std::to_string(i + 1) + ": \"" + x.substr(0, 200) + "\" -> \"" +
             y.substr(0, 200) + "\"";
    }
  }
  return "no line differs";
}

// The refusal of a mutant, or "" when it is one the issue allows: a StudyFileError naming the
// file and a line (only a missing key of the root table, which has no line of its own, may name
// none), with a message of bounded length.
inline std::string BadRefusal(const StudyFileError& e) {
  const std::string what = e.what();
  if (e.where().file.empty()) return "refusal without a file: " + what;
  if (e.where().line <= 0) return "refusal without a line: " + what;
  if (what.size() > 2000) return "a message of " + std::to_string(what.size()) + " characters";
  return "";
}

// (file to mutate, study to validate): every study file, and each include-only file with a study
// that includes it (so that keys of included files are mutated too).
inline std::vector<std::pair<std::filesystem::path, std::filesystem::path>> Targets(
    const std::filesystem::path& tree) {
  namespace fs = std::filesystem;
  std::vector<std::pair<fs::path, fs::path>> targets;
  for (const auto& e : fs::recursive_directory_iterator(tree)) {
    const fs::path& p = e.path();
    if (p.extension() != ".toml" || p.parent_path().filename() == "drivelines") continue;
    if (p.filename().string().rfind("driveline_", 0) == 0) continue;
    targets.emplace_back(p, p);
  }
  std::sort(targets.begin(), targets.end());
  targets.emplace_back(tree / "ncv" / "driveline_ch3.toml", tree / "ncv" / "smoke.toml");
  for (const char* d : {"ah64_config1", "fmc_config2", "fmc_config2_amb2_at_3p66", "rig_config1",
                        "rig_config2", "rig_conventional"}) {
    targets.emplace_back(tree / "drivelines" / (std::string(d) + ".toml"),
                         tree / "rotordynamics" / (std::string(d) + ".toml"));
  }
  targets.emplace_back(tree / "drivelines" / "ah64_config1_ncv.toml",
                       tree / "robust" / "config1_from_file.toml");
  targets.emplace_back(tree / "drivelines" / "rig_shafts.toml",
                       tree / "rotordynamics" / "rig_conventional.toml");
  targets.emplace_back(tree / "drivelines" / "fmc_config2_ambs_0p3_0p5_0p7.toml",
                       tree / "hinf" / "fmc_config2_savc_ambs_0p3_0p5_0p7.toml");
  return targets;
}

// A copy of studies/ to mutate in, removed when done.
struct StudyTree {
  std::filesystem::path root;
  explicit StudyTree(const std::string& tag)
      : root(std::filesystem::temp_directory_path() /
             ("design_fuzz_" + std::to_string(::getpid()) + "_" + tag)) {
    std::filesystem::remove_all(root);
    std::filesystem::copy(std::filesystem::path(DESIGN_SOURCE_DIR) / "studies", root,
                          std::filesystem::copy_options::recursive);
  }
  ~StudyTree() { std::filesystem::remove_all(root); }
};

// Validates `study` after `file` was given `mutant`; reports a problem with ADD_FAILURE. Counts
// acceptances and refusals. `original` is the Reading of the unmutated study.
struct Outcome {
  int accepted{0}, refused{0};
};
inline void ValidateMutant(const StudyRegistry& registry, const std::filesystem::path& tree,
                           const std::filesystem::path& file, const std::filesystem::path& study,
                           const std::string& original_text, const std::string& mutant,
                           const Reading& original, double max_seconds, const std::string& tag,
                           Outcome& outcome) {
  WriteText(file, mutant);
  const auto t0 = std::chrono::steady_clock::now();
  std::string problem;
  try {
    const ValidatedStudy v = ValidateStudyFile(registry, study.string());
    ++outcome.accepted;
    problem = SilentChange(original, Read(v));
  } catch (const StudyFileError& e) {
    ++outcome.refused;
    problem = BadRefusal(e);
  } catch (const std::exception& e) {
    ++outcome.refused;
    problem = "refused without a location: " + std::string(e.what());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (seconds > max_seconds) problem += " (took " + std::to_string(seconds) + " s)";
  if (!problem.empty()) {
    ADD_FAILURE() << tag << " of " << file.lexically_relative(tree) << " (validating "
                  << study.lexically_relative(tree) << "): " << problem.substr(0, 1500)
                  << "\n--- edit: " << FirstDifference(original_text, mutant);
  }
  WriteText(file, original_text);
}

}  // namespace fuzz

/// Mutates `count` times a file drawn from the shipped studies (seeded), validates each mutant
/// in a copy of the studies/ tree, and checks what the issue asks: no crash, no hang (each
/// mutant within `max_seconds_per_mutant`), every refusal a StudyFileError with file:line, and
/// no accepted mutant that changes the model silently (fuzz::SilentChange).
inline void FuzzShippedStudies(std::uint64_t seed, int count, double max_seconds_per_mutant) {
  namespace fs = std::filesystem;
  const fuzz::StudyTree tree(std::to_string(seed));
  const auto targets = fuzz::Targets(tree.root);
  ASSERT_GE(targets.size(), 20u);

  const StudyRegistry registry = BuiltinStudies();
  // The unmutated studies: each validates, with every key read (else the check below could not
  // tell a mutant's defect from the original's).
  std::map<fs::path, fuzz::Reading> originals;
  for (const auto& [file, study] : targets) {
    if (originals.count(study)) continue;
    const fuzz::Reading r = fuzz::Read(ValidateStudyFile(registry, study.string()));
    EXPECT_TRUE(r.unread.empty()) << study << ": " << (r.unread.empty() ? "" : r.unread[0]);
    originals.emplace(study, r);
  }
  std::mt19937_64 rng(seed);
  fuzz::Outcome outcome;
  for (int m = 0; m < count; ++m) {
    const auto& [file, study] = targets[static_cast<std::size_t>(rng() % targets.size())];
    const std::string original = fuzz::ReadText(file);
    const std::string mutant = fuzz::Mutate(original, rng);
    fuzz::ValidateMutant(registry, tree.root, file, study, original, mutant, originals.at(study),
                         max_seconds_per_mutant,
                         "mutant " + std::to_string(m) + " (seed " + std::to_string(seed) + ")",
                         outcome);
  }
  // The mutations must not be so mild that everything passes, nor so wild that nothing does.
  EXPECT_GT(outcome.refused, count / 4);
  EXPECT_GT(outcome.accepted, count / 50);
  std::printf("fuzz seed %llu: %d mutants, %d accepted, %d refused\n",
              static_cast<unsigned long long>(seed), count, outcome.accepted, outcome.refused);
}

/// Every assignment of `file` (and every entry of its inline tables and arrays) given each of
/// `values` in turn, validated through `study`: the systematic counterpart of the random fuzz,
/// so that a defect on one key of a large file is found every time (the `amb_pd = nan` bug was
/// one key of the AH-64 driveline). Returns the number of mutants.
inline int EveryValueOfEveryKey(const std::string& file_rel, const std::string& study_rel,
                                const std::vector<std::string>& values, double max_seconds) {
  namespace fs = std::filesystem;
  const fuzz::StudyTree tree("every_" + std::to_string(std::hash<std::string>{}(file_rel)));
  const fs::path file = tree.root / file_rel, study = tree.root / study_rel;
  const StudyRegistry registry = BuiltinStudies();
  const fuzz::Reading original = fuzz::Read(ValidateStudyFile(registry, study.string()));
  EXPECT_TRUE(original.unread.empty()) << original.unread.size() << " unread keys";
  const std::string text = fuzz::ReadText(file);
  const std::vector<std::string> lines = fuzz::Lines(text);
  fuzz::Outcome outcome;
  int mutants = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    const std::size_t eq = l.find(" = ");
    if (eq == std::string::npos || l[0] == '#') continue;
    // Where a value starts: after " = ", and after each '=' or ',' inside an inline value.
    std::vector<std::size_t> starts{eq + 3};
    const bool composite = l.find_first_of("{[", eq) != std::string::npos;
    for (std::size_t k = eq + 3; composite && k < l.size(); ++k) {
      if (l[k] == '"') k = l.find('"', k + 1);  // skip strings
      if (k == std::string::npos) break;
      if (l[k] == '=' || l[k] == ',' || (l[k] == '[' && k > eq + 3)) starts.push_back(k + 1);
    }
    for (std::size_t from : starts) {
      std::size_t to = from == eq + 3 ? l.size() : l.find_first_of(",}]", from);
      if (to == std::string::npos) to = l.size();
      // An inner start before a key (`{ a = 1`): the key stays, its value is what follows '='.
      if (from != eq + 3 && l.substr(from, to - from).find('=') != std::string::npos) continue;
      for (const std::string& v : values) {
        std::vector<std::string> mutated = lines;
        mutated[i] = l.substr(0, from) + (from == eq + 3 ? "" : " ") + v + l.substr(to);
        fuzz::ValidateMutant(registry, tree.root, file, study, text, fuzz::Join(mutated), original,
                             max_seconds, "value " + v.substr(0, 20), outcome);
        ++mutants;
      }
    }
  }
  std::printf("%s: %d mutants, %d accepted, %d refused\n", file_rel.c_str(), mutants,
              outcome.accepted, outcome.refused);
  return mutants;
}

}  // namespace design::study::testing
