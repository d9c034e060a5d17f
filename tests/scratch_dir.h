#pragma once
// A fresh scratch folder per test: <tmp>/<prefix>_<pid>_<test name>, emptied and created; the
// fixtures of the sweep, CLI, MPI and study-edge tests remove it in TearDown.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace design::testing {

inline std::filesystem::path FreshDirForThisTest(const std::string& prefix) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      (prefix + "_" + std::to_string(getpid()) + "_" +
       ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace design::testing
