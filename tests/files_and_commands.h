#pragma once
// Small helpers of the tests that work with files and programs: a fresh scratch folder per test,
// a file's bytes, and a shell command's exit code and combined output. No dependency on the
// library, so that the tests of the `design` program (CLI, MPI) can use them too.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

}  // namespace design::testing
