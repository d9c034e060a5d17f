// Plot specifications and the renderer: what plots.json carries, and that a heatmap with a fixed
// colour range draws its NaN cells (designs stopped at their first unstable point) grey.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "design/study/output.h"
#include "study_test_support.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;

TEST(PlotSpec, ColourRangeAndNanLabelAreWrittenOnlyWhenSet) {
  PlotSpec p;
  p.kind = "heatmap";
  const nlohmann::json plain = p.ToJson();
  EXPECT_FALSE(plain.contains("vmin"));
  EXPECT_FALSE(plain.contains("vmax"));
  EXPECT_FALSE(plain.contains("nan_label"));
  p.vmin = 0.0;
  p.vmax = 1.0;
  p.nan_label = "not robust";
  const nlohmann::json set = p.ToJson();
  EXPECT_EQ(set.at("vmin").get<double>(), 0.0);
  EXPECT_EQ(set.at("vmax").get<double>(), 1.0);
  EXPECT_EQ(set.at("nan_label").get<std::string>(), "not robust");
}

// A 4 x 4 map whose lower half is NaN: with nan_label those cells must come out light grey
// (matplotlib "lightgray" = 211, 211, 211), about half of the axes area. Without it they are
// left white. Skips when /usr/bin/python3 has no matplotlib (the study would skip plots too).
TEST(RenderPlots, HeatmapDrawsNanCellsGreyWithAFixedRange) {
  const fs::path dir = testing::ScratchDir("design_plot_test");
  OutputDirectory out(dir.string());
  CsvTable t;
  t.columns = {"x", "y", "v"};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int iy = 0; iy < 4; ++iy) {
    for (int ix = 0; ix < 4; ++ix) t.rows.push_back({1.0 * ix, 1.0 * iy, iy < 2 ? nan : 0.5});
  }
  out.WriteTable("map.csv", t);
  for (bool label : {true, false}) {
    PlotSpec p;
    p.kind = "heatmap";
    p.file = label ? "grey.png" : "blank.png";
    p.csv = "map.csv";
    p.x = "x";
    p.y = {"y", "v"};
    p.vmin = 0.0;
    p.vmax = 1.0;
    if (label) p.nan_label = "stopped early";
    out.AddPlot(p);
  }
  const PlotReport report = RenderPlots(out, PlotOptions{});
  if (!report.rendered) GTEST_SKIP() << "plots not rendered: " << report.message;
  ASSERT_TRUE(fs::exists(dir / "grey.png"));
  ASSERT_TRUE(fs::exists(dir / "blank.png"));
  // Fraction of light-grey pixels, measured by matplotlib's own PNG reader.
  auto grey_fraction = [&](const std::string& png) {
    const std::string cmd =
        "/usr/bin/python3 -c \"import matplotlib.image as m, numpy as n; "
        "a = (m.imread('" +
        (dir / png).string() +
        "')[:, :, :3] * 255).round(); "
        "print(n.mean(n.all(n.abs(a - 211) <= 1, axis=2)))\" > " +
        (dir / "frac.txt").string();
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    std::ifstream is(dir / "frac.txt");
    double f = -1;
    is >> f;
    return f;
  };
  // The axes cover roughly 55 % of the 7 x 4.6 in figure; half of them are NaN cells.
  EXPECT_GT(grey_fraction("grey.png"), 0.15);
  EXPECT_LT(grey_fraction("blank.png"), 0.02);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace design::study
