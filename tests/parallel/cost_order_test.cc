// The measured cost model of Configuration I's box sweeps (ConfigurationOnePointCost, used as
// SweepSpec::relative_cost) against an independent measure of what a point costs: the Floquet
// engine's own step count (the design_point sweep's floquet_steps column). On one thread the
// journal holds the points in the order computed, which must be the costly ones first.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>

#include "design/study/runner.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;

// Ranks 0..n-1 of `v` (ties broken by position: the step counts are integers).
std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) r[order[k]] = static_cast<double>(k);
  return r;
}

double Spearman(const std::vector<double>& a, const std::vector<double>& b) {
  const std::vector<double> ra = Ranks(a), rb = Ranks(b);
  const double n = static_cast<double>(a.size()), mean = (n - 1) / 2;
  double cov = 0, va = 0, vb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    cov += (ra[i] - mean) * (rb[i] - mean);
    va += (ra[i] - mean) * (ra[i] - mean);
    vb += (rb[i] - mean) * (rb[i] - mean);
  }
  return cov / std::sqrt(va * vb);
}

TEST(ConfigurationOneCostOrder, TheBoxSweepComputesThePointsWithTheMostFloquetStepsFirst) {
  const fs::path dir =
      fs::temp_directory_path() / ("design_cost_order_test_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The robust smoke study over a box whose points differ in cost (no speed 0: the frozen-phase
  // analysis takes no Floquet steps, so steps do not measure its cost).
  const std::string study = (dir / "box.toml").string();
  std::ofstream(study) << "include = [\"" << DESIGN_SOURCE_DIR << "/studies/robust/smoke.toml\"]\n"
                       << "[box]\nspeed_rpm = [102, 510, 1020, 2551, 5000]\n"
                       << "load_torque_Nm = [0]\nmisalignment_deg = [0, 4, 8]\n"
                       << "temperature_deviation_degF = [0]\n";
  RunOptions o;
  o.output_dir = (dir / "out").string();
  o.cost_order = true;
  o.plots.enabled = false;  // one thread: the journal order is the order of computation
  SilentProgress quiet;
  const RunReport r = RunStudyFile(BuiltinStudies(), study, o, quiet);
  ASSERT_EQ(r.status.code, StudyStatus::Code::kComplete) << r.status.message;

  std::vector<double> position, steps;
  std::ifstream journal(dir / "out" / "journal-design_point.jsonl");
  for (std::string line; std::getline(journal, line);) {
    const nlohmann::json j = nlohmann::json::parse(line);
    if (!j.contains("i")) continue;
    position.push_back(-static_cast<double>(position.size()));  // earlier = larger
    steps.push_back(j["v"][2].get<double>());
  }
  ASSERT_EQ(steps.size(), 15u);
  const double rho = Spearman(position, steps);
  EXPECT_GT(rho, 0.7) << "computation order vs Floquet steps (1: costliest first)";
  // Index order (o.cost_order = false) gives rho = -0.66 here: the costly 8 deg points last.
  fs::remove_all(dir);
}

}  // namespace
}  // namespace design::study
