#pragma once
// Small helpers of the tests that work with files and programs: a fresh scratch folder per test,
// a file's bytes, and a shell command's exit code and combined output. No dependency on the
// library, so that the tests of the `design` program (CLI, MPI) can use them too.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>

namespace design::testing {

/// <tmp>/<prefix>_<pid>_<test name>, emptied and created; the fixtures remove it in TearDown.
inline std::filesystem::path FreshDirForThisTest(const std::string& prefix) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      (prefix + "_" + std::to_string(getpid()) + "_" +
       ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The bytes of a file ("" if it cannot be read).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream is(path, std::ios::binary);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

/// A shell command's exit code (-1 if it did not exit normally) and its stdout and stderr.
struct CommandOutcome {
  int exit_code{-1};
  std::string output;
};

/// Runs `command` through the shell with stderr joined to stdout.
inline CommandOutcome RunCommand(const std::string& command) {
  CommandOutcome o;
  std::FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return o;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) o.output.append(buf, n);
  const int status = pclose(p);
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

/// Starts `command` through the shell in the background, its stdout and stderr into the file
/// `log`; returns the shell's pid (-1 if it could not start).
inline pid_t StartCommand(const std::string& command, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string cmd = command + " > " + log + " 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

/// Polls `done()` every 20 ms for at most `seconds`; whether it became true.
inline bool WaitUntil(const std::function<bool()>& done, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

/// What a sweep journal holds as a resume reads it (lines ending in a newline; a torn last line
/// is not counted): the points' lines {"i":..,"v":..}, the parts' lines {"i":..,"p":..,"v":..}
/// of points computed in parts, and per point the keys of its parts.
struct JournalTally {
  std::size_t points{0};
  std::size_t parts{0};
  std::set<std::size_t> finished;  ///< points with a line of their own
  std::map<std::size_t, std::multiset<unsigned long long>> part_keys;  ///< by point
  /// Points with saved parts but no line of their own: interrupted in the middle.
  std::size_t Unfinished() const {
    std::size_t n = 0;
    for (const auto& [i, keys] : part_keys) n += finished.count(i) ? 0 : 1;
    return n;
  }
  /// A part saved twice (a resume that recomputed a saved part).
  bool AnyPartTwice() const {
    for (const auto& [i, keys] : part_keys) {
      for (unsigned long long k : keys) {
        if (keys.count(k) > 1) return true;
      }
    }
    return false;
  }
};

/// Tallies the journal at `path` (empty if it cannot be read).
inline JournalTally TallyJournal(const std::filesystem::path& path) {
  JournalTally t;
  const std::string text = ReadFile(path);
  std::size_t begin = 0;
  for (std::size_t end; (end = text.find('\n', begin)) != std::string::npos; begin = end + 1) {
    const std::string line = text.substr(begin, end - begin);
    std::size_t i = 0;
    unsigned long long key = 0;
    if (std::sscanf(line.c_str(), "{\"i\":%zu,\"p\":%llu", &i, &key) == 2) {
      ++t.parts;
      t.part_keys[i].insert(key);
    } else if (std::sscanf(line.c_str(), "{\"i\":%zu,\"v\":", &i) == 1) {
      ++t.points;
      t.finished.insert(i);
    }
  }
  return t;
}

}  // namespace design::testing
