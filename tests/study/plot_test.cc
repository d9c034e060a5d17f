// Plot specifications and the renderer: what plots.json carries, and, per plot kind, that the
// renderer draws what the spec means. Each renderer test renders a small constructed CSV and
// reads the PNG back with matplotlib's own PNG reader (pixel colours are the evidence: the
// renderer's fixed colours are named beside each check). They skip when /usr/bin/python3 has no
// matplotlib (a study skips its plots then too).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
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

TEST(PlotSpec, NewFieldsAreWrittenOnlyWhenSet) {
  PlotSpec p;
  const nlohmann::json plain = p.ToJson();
  for (const char* key : {"categories", "center", "vbands", "whirl", "damping", "overdamped_ratio",
                          "orders", "y2", "y2label", "stations"}) {
    EXPECT_FALSE(plain.contains(key)) << key;
  }
  p.center = 0.0;
  p.categories = nlohmann::json::array({{{"value", 0}, {"label", "a"}, {"color", "red"}}});
  p.overdamped_ratio = 0.7;
  p.y2 = {"z"};
  const nlohmann::json set = p.ToJson();
  EXPECT_EQ(set.at("center").get<double>(), 0.0);
  EXPECT_EQ(set.at("categories").size(), 1u);
  EXPECT_EQ(set.at("overdamped_ratio").get<double>(), 0.7);
  EXPECT_EQ(set.at("y2").size(), 1u);
  for (const char* key : {"y_csv", "facet", "facet_label", "facet_scale"}) {
    EXPECT_FALSE(plain.contains(key)) << key;
  }
  p.y_csv = {"", "other.csv"};
  p.facet = "load_torque_N_m";
  p.facet_label = "T = {:g}";
  const nlohmann::json faceted = p.ToJson();
  EXPECT_EQ(faceted.at("y_csv").size(), 2u);
  EXPECT_EQ(faceted.at("facet").get<std::string>(), "load_torque_N_m");
  EXPECT_EQ(faceted.at("facet_label").get<std::string>(), "T = {:g}");
  EXPECT_FALSE(faceted.contains("facet_scale")) << "1 is the default";
}

TEST(PlotOptions, VectorFormatIsSvgPdfOrNothing) {
  PlotOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.vector_format = "svg";
  EXPECT_TRUE(o.IsValid(&error));
  o.vector_format = "eps";
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("vector_format"), std::string::npos) << error;
}

/// What the PNG holds of one colour (within `tolerance` per channel, 0..255): the fraction of
/// all pixels, the fractions in the top and bottom halves of the image, the first and last
/// pixel column that has it, in the whole image and in its bottom half, and its first and last
/// pixel row (-1 when none).
struct ColourStats {
  double fraction{-1}, top{-1}, bottom{-1};
  int first_column{-1}, last_column{-1};
  int bottom_first_column{-1}, bottom_last_column{-1};
  int first_row{-1}, last_row{-1};
};

ColourStats Colour(const fs::path& png, int r, int g, int b, int tolerance = 2) {
  const fs::path out = png.parent_path() / "colour.txt";
  std::ostringstream cmd;
  cmd << "/usr/bin/python3 -c \"import matplotlib.image as m, numpy as n; "
      << "a = (m.imread('" << png.string() << "')[:, :, :3] * 255).round(); "
      << "k = n.all(n.abs(a - n.array([" << r << "," << g << "," << b << "])) <= " << tolerance
      << ", axis=2); h = k.shape[0] // 2; c = n.nonzero(k.any(axis=0))[0]; "
      << "b = n.nonzero(k[h:].any(axis=0))[0]; r = n.nonzero(k.any(axis=1))[0]; "
      << "print(k.mean(), k[:h].mean(), k[h:].mean(), c.min() if c.size else -1, "
      << "c.max() if c.size else -1, b.min() if b.size else -1, b.max() if b.size else -1, "
      << "r.min() if r.size else -1, r.max() if r.size else -1)\" > " << out.string();
  EXPECT_EQ(std::system(cmd.str().c_str()), 0);
  std::ifstream is(out);
  ColourStats s;
  is >> s.fraction >> s.top >> s.bottom >> s.first_column >> s.last_column >>
      s.bottom_first_column >> s.bottom_last_column >> s.first_row >> s.last_row;
  return s;
}

/// Renders the plots of `out`; false (after GTEST_SKIP in the caller) when not rendered.
bool Rendered(const OutputDirectory& out, const PlotOptions& options = {}) {
  const PlotReport report = RenderPlots(out, options);
  if (!report.rendered) std::cerr << "plots not rendered: " << report.message << "\n";
  return report.rendered;
}

// The verdict maps: values 0 and 2 only, three categories. Each cell's colour is its category's
// and the legend (outside the axes) lists all three, so the absent category 1 still shows as a
// small legend patch; there is no continuous colour bar (viridis' middle, #21918c, is absent).
TEST(RenderPlots, CategoricalHeatmapHasFlatCategoryColoursAndALegendOfEveryCategory) {
  const fs::path dir = testing::ScratchDir("design_plot_categorical");
  OutputDirectory out(dir.string());
  CsvTable t;
  t.columns = {"kd", "kp", "verdict"};
  for (int iy = 0; iy < 6; ++iy) {
    for (int ix = 0; ix < 6; ++ix) {
      t.rows.push_back(
          {std::pow(10.0, ix * 0.5), std::pow(10.0, 3 + iy * 0.4), ix < 3 ? 0.0 : 2.0});
    }
  }
  out.WriteTable("map.csv", t);
  PlotSpec p;
  p.kind = "heatmap";
  p.file = "verdict.png";
  p.csv = "map.csv";
  p.x = "kd";
  p.y = {"kp", "verdict"};
  p.logx = p.logy = true;
  p.categories =
      nlohmann::json::array({{{"value", 0}, {"label", "unstable"}, {"color", "#d62728"}},
                             {{"value", 1}, {"label", "infeasible"}, {"color", "#ff7f0e"}},
                             {{"value", 2}, {"label", "feasible"}, {"color", "#2ca02c"}}});
  out.AddPlot(p);
  if (!Rendered(out)) GTEST_SKIP() << "matplotlib not available to /usr/bin/python3";
  const fs::path png = dir / "verdict.png";
  const ColourStats unstable = Colour(png, 0xd6, 0x27, 0x28);
  const ColourStats infeasible = Colour(png, 0xff, 0x7f, 0x0e);
  const ColourStats feasible = Colour(png, 0x2c, 0xa0, 0x2c);
  EXPECT_GT(unstable.fraction, 0.1);
  EXPECT_GT(feasible.fraction, 0.1);
  // Log-spaced cells on log axes are equal in width: the two halves of the map cover equal
  // columns (measured in the image's bottom half, below the legend at the top right).
  EXPECT_NEAR(unstable.bottom_last_column - unstable.bottom_first_column,
              feasible.bottom_last_column - feasible.bottom_first_column, 8);
  EXPECT_GT(infeasible.fraction, 0.0) << "the legend lists the absent category";
  EXPECT_LT(infeasible.fraction, 0.01) << "no cell has category 1";
  EXPECT_GT(infeasible.first_column, feasible.bottom_last_column) << "legend right of the map";
  EXPECT_EQ(Colour(png, 0x21, 0x91, 0x8c, 6).fraction, 0.0) << "no continuous colour bar";
  fs::remove_all(dir);
}

// A signed quantity over [-2, 1] with half its cells exactly 0: centred on 0 (TwoSlopeNorm) the
// zero cells are RdBu_r's neutral middle (247, 247, 247), the negative ones its blue end
// (5, 48, 97) and the positive ones its red end (103, 0, 31). Without a centre (the maps as they
// were: viridis over the data range) no cell is neutral.
TEST(RenderPlots, DivergingHeatmapDrawsZeroNeutralAndEachSignToItsEnd) {
  const fs::path dir = testing::ScratchDir("design_plot_diverging");
  OutputDirectory out(dir.string());
  CsvTable t;
  t.columns = {"x", "y", "v"};
  for (int iy = 0; iy < 4; ++iy) {
    for (int ix = 0; ix < 4; ++ix) {
      t.rows.push_back({1.0 * ix, 1.0 * iy, iy < 2 ? 0.0 : (ix < 2 ? -2.0 : 1.0)});
    }
  }
  out.WriteTable("map.csv", t);
  for (bool centred : {true, false}) {
    PlotSpec p;
    p.kind = "heatmap";
    p.file = centred ? "centred.png" : "linear.png";
    p.csv = "map.csv";
    p.x = "x";
    p.y = {"y", "v"};
    if (centred) p.center = 0.0;
    out.AddPlot(p);
  }
  if (!Rendered(out)) GTEST_SKIP() << "matplotlib not available to /usr/bin/python3";
  const fs::path centred = dir / "centred.png";
  EXPECT_GT(Colour(centred, 247, 247, 247).fraction, 0.15);
  EXPECT_GT(Colour(centred, 5, 48, 97).fraction, 0.05);
  EXPECT_GT(Colour(centred, 103, 0, 31).fraction, 0.05);
  EXPECT_LT(Colour(dir / "linear.png", 247, 247, 247).fraction, 0.01);
  fs::remove_all(dir);
}

// Frequency responses on log axes: markers at 1, 10 and 100 Hz (pure blue, red and green, no
// legend) lie equally spaced on a log axis and 1 : 10 on a linear one.
TEST(RenderPlots, LogAxisGivesEveryDecadeTheSameWidth) {
  const fs::path dir = testing::ScratchDir("design_plot_logx");
  OutputDirectory out(dir.string());
  CsvTable t;
  t.columns = {"frequency_Hz", "magnitude"};
  for (int k = 0; k <= 200; ++k) t.rows.push_back({std::pow(10.0, k / 100.0), 1.0});
  out.WriteTable("frf.csv", t);
  for (bool log : {true, false}) {
    PlotSpec p;
    p.file = log ? "log.png" : "linear.png";
    p.csv = "frf.csv";
    p.x = "frequency_Hz";
    p.y = {"magnitude"};
    p.styles = {"k-"};
    p.logx = log;
    p.markers = nlohmann::json::array({{{"x", 1.0}, {"y", 1.0}, {"color", "#0000ff"}},
                                       {{"x", 10.0}, {"y", 1.0}, {"color", "#ff0000"}},
                                       {{"x", 100.0}, {"y", 1.0}, {"color", "#00ff00"}}});
    out.AddPlot(p);
  }
  if (!Rendered(out)) GTEST_SKIP() << "matplotlib not available to /usr/bin/python3";
  auto spacing_ratio = [&](const std::string& png) {
    auto centre = [](const ColourStats& s) { return 0.5 * (s.first_column + s.last_column); };
    const double c1 = centre(Colour(dir / png, 0, 0, 255, 10));
    const double c10 = centre(Colour(dir / png, 255, 0, 0, 10));
    const double c100 = centre(Colour(dir / png, 0, 255, 0, 10));
    return (c100 - c10) / (c10 - c1);
  };
  EXPECT_NEAR(spacing_ratio("log.png"), 1.0, 0.05);
  EXPECT_NEAR(spacing_ratio("linear.png"), 10.0, 1.0);
  fs::remove_all(dir);
}

// Campbell: a forward branch (blue #1f77b4, solid) rising and a backward one (red #d62728,
// dashed) falling; made overdamped (zeta 0.9 >= 0.7), the backward branch is left out (no red
// at all: not drawn and not in the legend). The operating range is a translucent green band
// (#2ca02c at alpha 0.15 over white: 223, 241, 223).
TEST(RenderPlots, CampbellDistinguishesWhirlShowsTheBandAndLeavesOutOverdampedBranches) {
  const fs::path dir = testing::ScratchDir("design_plot_campbell");
  OutputDirectory out(dir.string());
  for (double zeta : {0.01, 0.9}) {
    CsvTable t;
    t.columns = {"speed_rad_s",           "branch1_frequency_Hz",
                 "branch2_frequency_Hz",  "branch1_damping_ratio",
                 "branch2_damping_ratio", "branch1_forward_index",
                 "branch2_forward_index", "1x_Hz"};
    for (int k = 0; k <= 50; ++k) {
      const double w = 20.0 * k;
      t.rows.push_back({w, 50 + 0.02 * w, 50 - 0.02 * w, 0.01, zeta, 1.0, -1.0, w / (2 * 3.14159)});
    }
    const std::string tag = zeta < 0.5 ? "damped" : "overdamped";
    out.WriteTable(tag + ".csv", t);
    PlotSpec p;
    p.kind = "campbell";
    p.file = tag + ".png";
    p.csv = tag + ".csv";
    p.x = "speed_rad_s";
    p.y = {"branch1_frequency_Hz", "branch2_frequency_Hz"};
    p.damping = {"branch1_damping_ratio", "branch2_damping_ratio"};
    p.whirl = {"branch1_forward_index", "branch2_forward_index"};
    p.overdamped_ratio = 0.7;
    p.orders = nlohmann::json::array({{{"column", "1x_Hz"}, {"label", "1×"}}});
    p.vbands = nlohmann::json::array({{{"lo", 600.0}, {"hi", 800.0}, {"label", "operating"}}});
    out.AddPlot(p);
  }
  if (!Rendered(out)) GTEST_SKIP() << "matplotlib not available to /usr/bin/python3";
  const ColourStats forward = Colour(dir / "damped.png", 0x1f, 0x77, 0xb4);
  const ColourStats backward = Colour(dir / "damped.png", 0xd6, 0x27, 0x28);
  const ColourStats band = Colour(dir / "damped.png", 223, 241, 223, 3);
  EXPECT_GT(forward.fraction, 1e-3);
  EXPECT_GT(backward.fraction, 1e-3);
  EXPECT_GT(band.fraction, 0.03);
  EXPECT_GT(Colour(dir / "overdamped.png", 0x1f, 0x77, 0xb4).fraction, 1e-3);
  EXPECT_EQ(Colour(dir / "overdamped.png", 0xd6, 0x27, 0x28).fraction, 0.0);
  fs::remove_all(dir);
}

// Floquet multipliers: the unit circle (grey 0.35 = 89, 89, 89) is drawn; a multiplier inside
// it is a blue dot (#1f77b4), one outside a red cross (#d62728), and with all inside no red.
TEST(RenderPlots, ComplexPlaneDrawsTheUnitCircleAndMarksPointsOutsideIt) {
  const fs::path dir = testing::ScratchDir("design_plot_complex");
  OutputDirectory out(dir.string());
  for (bool unstable : {true, false}) {
    CsvTable t;
    t.columns = {"re", "im"};
    t.rows = {{0.5, 0.2}, {0.5, -0.2}, {unstable ? 1.3 : 0.9, 0.0}};
    const std::string tag = unstable ? "unstable" : "stable";
    out.WriteTable(tag + ".csv", t);
    PlotSpec p;
    p.kind = "complex_plane";
    p.file = tag + ".png";
    p.csv = tag + ".csv";
    p.x = "re";
    p.y = {"im"};
    out.AddPlot(p);
  }
  if (!Rendered(out)) GTEST_SKIP() << "matplotlib not available to /usr/bin/python3";
  const fs::path png = dir / "unstable.png";
  EXPECT_GT(Colour(png, 89, 89, 89, 3).fraction, 1e-3);
  EXPECT_GT(Colour(png, 0x1f, 0x77, 0xb4).fraction, 1e-4);
  EXPECT_GT(Colour(png, 0xd6, 0x27, 0x28).fraction, 1e-4);
  EXPECT_EQ(Colour(dir / "stable.png", 0xd6, 0x27, 0x28).fraction, 0.0);
  fs::remove_all(dir);
}

// Mode shapes: one panel per plane (y above, z below), with the bearing (navy #000080), AMB
// (magenta #ff00ff) and joint (teal #008080) positions marked in both.
TEST(RenderPlots, ModeShapeHasBothPlanesWithStationsMarkedInEach) {
  const fs::path dir = testing::ScratchDir("design_plot_modes");
  OutputDirectory out(dir.string());
  CsvTable t;
  t.columns = {"x_m", "mode1_y", "mode1_z"};
  for (int k = 0; k <= 40; ++k) {
    const double x = k / 40.0;
    t.rows.push_back({x, std::sin(3.14159 * x), 0.5 * std::sin(2 * 3.14159 * x)});
  }
  out.WriteTable("shapes.csv", t);
  PlotSpec p;
  p.kind = "mode_shape";
  p.file = "shapes.png";
  p.csv = "shapes.csv";
  p.x = "x_m";
  p.y = {"mode1_y"};
  p.y2 = {"mode1_z"};
  p.stations = nlohmann::json::array({{{"x", 0.0}, {"kind", "bearing"}, {"label", "bearing"}},
                                      {{"x", 0.3}, {"kind", "amb"}, {"label", "AMB"}},
                                      {{"x", 0.6}, {"kind", "joint"}, {"label", "joint"}}});
  out.AddPlot(p);
  if (!Rendered(out)) GTEST_SKIP() << "matplotlib not available to /usr/bin/python3";
  const fs::path png = dir / "shapes.png";
  for (const ColourStats& s :
       {Colour(png, 0, 0, 0x80), Colour(png, 0xff, 0, 0xff), Colour(png, 0, 0x80, 0x80)}) {
    EXPECT_GT(s.top, 1e-4);
    EXPECT_GT(s.bottom, 1e-4);
  }
  fs::remove_all(dir);
}

// The full-box maps: one panel per load torque, stacked, on one diverging scale. The top panel
// (torque 0) holds -2 and -1, the bottom one (torque 2500) -1 and +1: RdBu_r's blue end
// (5, 48, 97) only on top, its red end (103, 0, 31) only below, and -1 the same colour in both
// (TwoSlopeNorm over [-2, 1]: 0.25 of the map, (107, 172, 209)), which per-panel scales would
// not give. A marker bound to the bottom panel (pure green) is drawn there only. The colour bar,
// spanning both panels, holds each end colour over a few pixels only.
TEST(RenderPlots, FacetedHeatmapDrawsOnePanelPerValueOnOneColourScale) {
  const fs::path dir = testing::ScratchDir("design_plot_facets");
  OutputDirectory out(dir.string());
  CsvTable t;
  t.columns = {"misalignment_rad", "load_torque_N_m", "speed_rad_s", "exponent"};
  for (double torque : {0.0, 2500.0}) {
    for (int im = 0; im < 3; ++im) {
      for (int is = 0; is < 8; ++is) {
        const double v = torque == 0.0 ? (is < 4 ? -2.0 : -1.0) : (is < 4 ? -1.0 : 1.0);
        t.rows.push_back({0.05 * im, torque, 100.0 * (is + 1), v});
      }
    }
  }
  out.WriteTable("box.csv", t);
  PlotSpec p;
  p.kind = "heatmap";
  p.file = "facets.png";
  p.csv = "box.csv";
  p.x = "speed_rad_s";
  p.y = {"misalignment_rad", "exponent"};
  p.y_scales = {180.0 / 3.14159, 1.0};
  p.center = 0.0;
  p.facet = "load_torque_N_m";
  p.facet_label = "load torque {:g} N m";
  p.markers = nlohmann::json::array(
      {{{"x", 700.0}, {"y", 5.0}, {"facet", 2500.0}, {"color", "#00ff00"}, {"size", 14}}});
  out.AddPlot(p);
  if (!Rendered(out)) GTEST_SKIP() << "matplotlib not available to /usr/bin/python3";
  const fs::path png = dir / "facets.png";
  const ColourStats blue = Colour(png, 5, 48, 97);
  const ColourStats red = Colour(png, 103, 0, 31);
  const ColourStats minus_one = Colour(png, 107, 172, 209);
  const ColourStats marker = Colour(png, 0, 255, 0, 10);
  EXPECT_GT(blue.top, 0.1);
  EXPECT_LT(blue.bottom, 0.02) << "no -2 cell in the bottom panel";
  EXPECT_GT(red.bottom, 0.1);
  EXPECT_LT(red.top, 0.02) << "no +1 cell in the top panel";
  EXPECT_GT(minus_one.top, 0.1);
  EXPECT_GT(minus_one.bottom, 0.1) << "-1 has one colour in both panels";
  EXPECT_EQ(marker.top, 0.0);
  EXPECT_GT(marker.bottom, 1e-4);
  fs::remove_all(dir);
}

// The full-box maps mark their operating points: with mark_samples the cells of a 3 x 2 box
// (all +1: RdBu_r's red end, 103, 0, 31) end at the outermost samples, so the corner sample
// (1000 RPM, 0°; a green marker) sits on the red area's corner; in the plain map the cells are
// centred on the samples and that sample lies a sixth of the map's width inside it (the first
// cell spans 0..2000 of 0..6000).
TEST(RenderPlots, HeatmapWithMarkedSamplesCoversTheSampledBoxOnly) {
  const fs::path dir = testing::ScratchDir("design_plot_samples");
  OutputDirectory out(dir.string());
  CsvTable t;
  t.columns = {"speed_rpm", "misalignment_deg", "v"};
  for (double m : {0.0, 8.0}) {
    for (double w : {1000.0, 3000.0, 5000.0}) t.rows.push_back({w, m, 1.0});
  }
  out.WriteTable("box.csv", t);
  for (bool marked : {true, false}) {
    PlotSpec p;
    p.kind = "heatmap";
    p.file = marked ? "marked.png" : "plain.png";
    p.csv = "box.csv";
    p.x = "speed_rpm";
    p.y = {"misalignment_deg", "v"};
    p.center = 0.0;
    p.vmin = -1.0;
    p.vmax = 1.0;
    p.mark_samples = marked;
    p.markers =
        nlohmann::json::array({{{"x", 1000.0}, {"y", 0.0}, {"marker", "o"}, {"color", "#00ff00"}}});
    out.AddPlot(p);
  }
  if (!Rendered(out)) GTEST_SKIP() << "matplotlib not available to /usr/bin/python3";
  for (bool marked : {true, false}) {
    const fs::path png = dir / (marked ? "marked.png" : "plain.png");
    const ColourStats red = Colour(png, 103, 0, 31);
    const ColourStats green = Colour(png, 0, 255, 0, 10);
    ASSERT_GT(red.fraction, 0.1) << png;
    ASSERT_GT(green.fraction, 0.0) << png;
    const double column = 0.5 * (green.first_column + green.last_column);
    const double row = 0.5 * (green.first_row + green.last_row);
    const double width = red.last_column - red.first_column;
    if (marked) {
      EXPECT_NEAR(column, red.first_column, 3) << "the cells start at the first speed";
      EXPECT_NEAR(row, red.last_row, 3) << "and at 0°, not below it";
    } else {
      EXPECT_NEAR(column - red.first_column, width / 6, 4);
    }
  }
  fs::remove_all(dir);
}

// The convergence plot's y axis: with symlog_y = 2, markers at -2, 0, 2 (magenta, cyan,
// yellow) are equally spaced (the linear part) and so are 10, 100, 1000 (red, green, blue: one
// per decade); with linscale 3 each half of the linear part is 3 / (1 - 1/10) decades long
// (matplotlib's SymmetricalLogTransform), so the 0 -> 2 spacing is 5/3 of the 10 -> 1000 one. On a
// linear axis 10 -> 100 is a tenth of 100 -> 1000 instead.
TEST(RenderPlots, SymlogAxisIsLinearNearZeroAndLogarithmicBeyond) {
  const fs::path dir = testing::ScratchDir("design_plot_symlog");
  OutputDirectory out(dir.string());
  CsvTable t;
  t.columns = {"evaluation", "F"};
  for (int k = 0; k <= 6; ++k) t.rows.push_back({1.0 * k, k < 3 ? -2.0 + 2.0 * k : 0.0});
  t.rows.push_back({7.0, 1000.0});
  out.WriteTable("history.csv", t);
  const nlohmann::json markers =
      nlohmann::json::array({{{"x", 0.0}, {"y", -2.0}, {"color", "#ff00ff"}},
                             {{"x", 1.0}, {"y", 0.0}, {"color", "#00ffff"}},
                             {{"x", 2.0}, {"y", 2.0}, {"color", "#ffff00"}},
                             {{"x", 3.0}, {"y", 10.0}, {"color", "#ff0000"}},
                             {{"x", 4.0}, {"y", 100.0}, {"color", "#00ff00"}},
                             {{"x", 5.0}, {"y", 1000.0}, {"color", "#0000ff"}}});
  for (bool symlog : {true, false}) {
    PlotSpec p;
    p.file = symlog ? "symlog.png" : "linear.png";
    p.csv = "history.csv";
    p.x = "evaluation";
    p.y = {"F"};
    p.styles = {"k."};
    p.markers = markers;
    if (symlog) p.symlog_y = 2.0;
    out.AddPlot(p);
  }
  if (!Rendered(out)) GTEST_SKIP() << "matplotlib not available to /usr/bin/python3";
  auto row = [&](const std::string& png, int r, int g, int b) {
    const ColourStats s = Colour(dir / png, r, g, b, 10);
    EXPECT_GE(s.first_row, 0) << png << " " << r << "," << g << "," << b;
    return 0.5 * (s.first_row + s.last_row);
  };
  const double m2 = row("symlog.png", 255, 0, 255), z = row("symlog.png", 0, 255, 255);
  const double p2 = row("symlog.png", 255, 255, 0), p10 = row("symlog.png", 255, 0, 0);
  const double p100 = row("symlog.png", 0, 255, 0), p1000 = row("symlog.png", 0, 0, 255);
  EXPECT_NEAR((z - p2) / (m2 - z), 1.0, 0.05);
  EXPECT_NEAR((p10 - p100) / (p100 - p1000), 1.0, 0.05);
  EXPECT_NEAR((z - p2) / (p10 - p1000), 5.0 / 3.0, 0.1);
  const double l10 = row("linear.png", 255, 0, 0), l100 = row("linear.png", 0, 255, 0);
  const double l1000 = row("linear.png", 0, 0, 255);
  EXPECT_NEAR((l10 - l100) / (l100 - l1000), 0.1, 0.02);
  fs::remove_all(dir);
}

// Two designs' sweeps on their own speeds in one line plot: a pure blue series (squares) from
// the plot's table over x in [0, 1] and a pure red one from a second table (y_csv) over [2, 3].
// Each spans its own columns, the same width, with a gap between; read from the main table instead,
// the red series would lie on the blue one. Labels starting with "_" keep the legend (whose samples
// would have both colours) out.
TEST(RenderPlots, LineSeriesFromAnotherTableUsesItsOwnSamples) {
  const fs::path dir = testing::ScratchDir("design_plot_y_csv");
  OutputDirectory out(dir.string());
  CsvTable a, b;
  a.columns = b.columns = {"speed_rpm", "current_A"};
  a.rows = {{0.0, 1.0}, {0.5, 1.2}, {1.0, 1.0}};
  b.rows = {{2.0, 2.0}, {2.5, 1.8}, {3.0, 2.0}};
  out.WriteTable("optimised.csv", a);
  out.WriteTable("thesis.csv", b);
  PlotSpec p;
  p.file = "both.png";
  p.csv = "optimised.csv";
  p.x = "speed_rpm";
  p.y = {"current_A", "current_A"};
  p.y_csv = {"", "thesis.csv"};
  p.styles = {"bs-", "rs-"};
  p.labels = {"_optimised", "_thesis"};
  out.AddPlot(p);
  if (!Rendered(out)) GTEST_SKIP() << "matplotlib not available to /usr/bin/python3";
  const fs::path png = dir / "both.png";
  const ColourStats blue = Colour(png, 0, 0, 255, 10);
  const ColourStats red = Colour(png, 255, 0, 0, 10);
  ASSERT_GT(blue.fraction, 1e-4);
  ASSERT_GT(red.fraction, 1e-4);
  const int blue_width = blue.last_column - blue.first_column;
  const int red_width = red.last_column - red.first_column;
  EXPECT_GT(red.first_column, blue.last_column + blue_width / 2) << "red from its own table";
  EXPECT_NEAR(red_width, blue_width, 6);
  fs::remove_all(dir);
}

// Campbell diagram of modes without whirl columns (the pid_optimization closed loop has its
// eigenvalues, not their eigenvectors): every branch drawn alike in purple (#9467bd), none in
// the forward blue, backward red or the dotted "mixed" grey (#7f7f7f) it would otherwise claim
// (a zero forward index); an
// overdamped branch (ζ = 0.9 ≥ 0.7) is still left out, so only one purple line is drawn.
TEST(RenderPlots, CampbellWithoutWhirlDrawsEveryBranchAlike) {
  const fs::path dir = testing::ScratchDir("design_plot_campbell_plain");
  OutputDirectory out(dir.string());
  for (double zeta : {0.01, 0.9}) {
    CsvTable t;
    t.columns = {"speed_rad_s",         "mode1_frequency_Hz",  "mode2_frequency_Hz",
                 "mode1_damping_ratio", "mode2_damping_ratio", "1x_Hz"};
    for (int k = 0; k <= 50; ++k) {
      const double w = 20.0 * k;
      t.rows.push_back({w, 50 + 0.02 * w, 90 - 0.02 * w, 0.01, zeta, w / (2 * 3.14159)});
    }
    const std::string tag = zeta < 0.5 ? "damped" : "overdamped";
    out.WriteTable(tag + ".csv", t);
    PlotSpec p;
    p.kind = "campbell";
    p.file = tag + ".png";
    p.csv = tag + ".csv";
    p.x = "speed_rad_s";
    p.y = {"mode1_frequency_Hz", "mode2_frequency_Hz"};
    p.damping = {"mode1_damping_ratio", "mode2_damping_ratio"};
    p.overdamped_ratio = 0.7;
    p.orders = nlohmann::json::array({{{"column", "1x_Hz"}, {"label", "1×"}}});
    out.AddPlot(p);
  }
  if (!Rendered(out)) GTEST_SKIP() << "matplotlib not available to /usr/bin/python3";
  const fs::path damped = dir / "damped.png", overdamped = dir / "overdamped.png";
  const double both = Colour(damped, 0x94, 0x67, 0xbd).fraction;
  const double one = Colour(overdamped, 0x94, 0x67, 0xbd).fraction;
  EXPECT_GT(both, 1e-3);
  EXPECT_NEAR(one / both, 0.5, 0.15) << "the overdamped branch left out";
  for (const fs::path& png : {damped, overdamped}) {
    EXPECT_EQ(Colour(png, 0x1f, 0x77, 0xb4).fraction, 0.0) << png;
    EXPECT_EQ(Colour(png, 0xd6, 0x27, 0x28).fraction, 0.0) << png;
    // Anti-aliased text has a few pixels of this grey (1.5e-4); the two branches drawn as
    // "mixed" give 1.1e-3.
    EXPECT_LT(Colour(png, 0x7f, 0x7f, 0x7f).fraction, 4e-4) << png;
  }
  fs::remove_all(dir);
}

// --plot-format svg: each plot is also written as an SVG beside its PNG and reported.
TEST(RenderPlots, VectorFormatWritesAnSvgBesideEachPng) {
  const fs::path dir = testing::ScratchDir("design_plot_svg");
  OutputDirectory out(dir.string());
  CsvTable t;
  t.columns = {"x", "y"};
  t.rows = {{0, 0}, {1, 1}};
  out.WriteTable("line.csv", t);
  PlotSpec p;
  p.file = "line.png";
  p.csv = "line.csv";
  p.x = "x";
  p.y = {"y"};
  out.AddPlot(p);
  PlotOptions o;
  o.vector_format = "svg";
  const PlotReport report = RenderPlots(out, o);
  if (!report.rendered) GTEST_SKIP() << "plots not rendered: " << report.message;
  EXPECT_TRUE(fs::exists(dir / "line.png"));
  EXPECT_NE(testing::ReadFile(dir / "line.svg").find("<svg"), std::string::npos);
  EXPECT_EQ(report.files, (std::vector<std::string>{"line.png", "line.svg"}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace design::study
