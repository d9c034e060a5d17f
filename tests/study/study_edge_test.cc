// `design validate` refuses what `design run` would refuse, at the study edge with file, line,
// key and the allowed range: values that used to validate and then fail (or mislead) the run.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "design/study/runner.h"
#include "files_and_commands.h"
#include "study/expect_rejected.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;
using testing::ExpectRejected;

class StudyEdge : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = design::testing::FreshDirForThisTest("design_edge_test"); }
  void TearDown() override { fs::remove_all(dir_); }
  // The shipped study `rel` (under studies/) with `from` replaced by `to`, written beside a
  // copy of its folder (so that includes resolve).
  std::string Mutant(const std::string& rel, const std::string& from, const std::string& to) {
    const fs::path src = fs::path(DESIGN_SOURCE_DIR) / "studies" / rel;
    fs::copy(src.parent_path(), dir_ / src.parent_path().filename(),
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    std::ifstream is(src);
    std::stringstream ss;
    ss << is.rdbuf();
    std::string text = ss.str();
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from << " not in " << rel;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const fs::path out = dir_ / src.parent_path().filename() / src.filename();
    std::ofstream(out, std::ios::trunc) << text;
    return out.string();
  }
  fs::path dir_;
};

TEST_F(StudyEdge, AFloquetPeriodOutsideOneNanosecondToAGigasecondIsRefused) {
  // 1e-20 s gave "marginal, error estimate 0 (converged)" for a stable system, 1e-320 s NaN.
  for (const char* period : {"1e-20", "1e-320", "1e10"}) {
    const std::string f = Mutant("floquet/damped_mathieu.toml", "period_s = 3.141592653589793",
                                 std::string("period_s = ") + period);
    ExpectRejected(
        [&] { ValidateStudyFile(BuiltinStudies(), f); },
        {"damped_mathieu.toml:8:1", "system.period_s", "[1e-09, 1000000000]", "seconds"});
  }
}

TEST_F(StudyEdge, AFloquetSpeedGivingSuchAPeriodIsRefused) {
  const std::string f =
      Mutant("floquet/damped_mathieu.toml", "period_s = 3.141592653589793", "speed_rpm = 1e-300");
  ExpectRejected([&] { ValidateStudyFile(BuiltinStudies(), f); },
                 {"damped_mathieu.toml:8:1", "system.speed_rpm", "[1e-09, 1000000000]"});
}

TEST_F(StudyEdge, AnNcvMapSpeedOutsideItsRangeIsRefused) {
  // 1e-320 used to validate and stop the run after the whirl sweep ("period_s must be finite").
  for (const char* speed : {"1e-320", "0", "1e300"}) {
    const std::string f = Mutant("ncv/smoke.toml", "from = 0.5", std::string("from = ") + speed);
    ExpectRejected([&] { ValidateStudyFile(BuiltinStudies(), f); },
                   {"smoke.toml:17:1", "map[0].speed.from", "[1e-06, 1000000]"});
  }
}

}  // namespace
}  // namespace design::study
