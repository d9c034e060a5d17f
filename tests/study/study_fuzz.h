#pragma once
// A seeded mutation fuzz of the shipped study files through the `design validate` path: every
// mutant must be accepted or refused with a StudyFileError that names file and line; nothing
// may crash, hang or throw anything else. The mutations are the hostile edits that found the
// defects of issue 16 (extreme numbers, wrong types, NUL bytes, huge strings, lost or doubled
// lines, cut files).

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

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
  const std::size_t kind = pick(10);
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

}  // namespace fuzz

/// Mutates `count` times a file drawn from the shipped studies (seeded), validates each mutant
/// in a copy of the studies/ tree, and checks what the issue asks: no crash, no hang (each
/// mutant within `max_seconds_per_mutant`), every refusal a StudyFileError with file:line.
inline void FuzzShippedStudies(std::uint64_t seed, int count, double max_seconds_per_mutant) {
  namespace fs = std::filesystem;
  const fs::path source = fs::path(DESIGN_SOURCE_DIR) / "studies";
  const fs::path tree = fs::temp_directory_path() /
                        ("design_fuzz_" + std::to_string(::getpid()) + "_" + std::to_string(seed));
  fs::remove_all(tree);
  fs::copy(source, tree, fs::copy_options::recursive);
  // Study files, and include-only files with a study that includes them.
  std::vector<std::pair<fs::path, fs::path>> targets;  // (file to mutate, study to validate)
  for (const auto& e : fs::recursive_directory_iterator(tree)) {
    const fs::path& p = e.path();
    if (p.extension() != ".toml" || p.parent_path().filename() == "drivelines") continue;
    if (p.filename().string().rfind("driveline_", 0) == 0) continue;
    targets.emplace_back(p, p);
  }
  std::sort(targets.begin(), targets.end());
  targets.emplace_back(tree / "ncv" / "driveline_ch3.toml", tree / "ncv" / "smoke.toml");
  targets.emplace_back(tree / "drivelines" / "fmc_config2.toml",
                       tree / "drivelines" / "fmc_config2_amb2_at_3p66.toml");
  ASSERT_GE(targets.size(), 20u);

  const StudyRegistry registry = BuiltinStudies();
  std::mt19937_64 rng(seed);
  int accepted = 0, refused = 0;
  for (int m = 0; m < count; ++m) {
    const auto& [file, study] = targets[static_cast<std::size_t>(rng() % targets.size())];
    const std::string original = fuzz::ReadText(file);
    const std::string mutant = fuzz::Mutate(original, rng);
    fuzz::WriteText(file, mutant);
    const auto t0 = std::chrono::steady_clock::now();
    std::string problem;
    try {
      ValidateStudyFile(registry, study.string());
      ++accepted;
    } catch (const StudyFileError& e) {
      ++refused;
      // Only a key of the root table (which has no line of its own) may go without one.
      if (e.where().line <= 0 && e.key_path().find('.') != std::string::npos) {
        problem = "refusal without a line: " + std::string(e.what());
      }
      if (std::string(e.what()).size() > 2000)
        problem = "a message of " + std::to_string(std::strlen(e.what())) + " characters";
    } catch (const std::exception& e) {
      problem = "refused without a location: " + std::string(e.what());
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (seconds > max_seconds_per_mutant) {
      problem += " (took " + std::to_string(seconds) + " s)";
    }
    if (!problem.empty()) {
      ADD_FAILURE() << "mutant " << m << " of " << file.lexically_relative(tree) << " (seed "
                    << seed << "): " << problem.substr(0, 600) << "\n--- mutant ---\n"
                    << mutant.substr(0, 3000);
    }
    fuzz::WriteText(file, original);
  }
  fs::remove_all(tree);
  // The mutations must not be so mild that everything passes, nor so wild that nothing does.
  EXPECT_GT(refused, count / 4);
  EXPECT_GT(accepted, count / 50);
  std::printf("fuzz seed %llu: %d mutants, %d accepted, %d refused\n",
              static_cast<unsigned long long>(seed), count, accepted, refused);
}

}  // namespace design::study::testing
