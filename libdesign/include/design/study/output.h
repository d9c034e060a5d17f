#pragma once
// What a study writes: an output folder with results.json, CSV tables and plot specifications
// that a small renderer turns into PNG files.

#include <Eigen/Core>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace design::study {

/// A numeric table written as CSV. Column names carry their unit (`speed_rad_s`).
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  /// Written as leading `# ` comment lines (what the table is, how it was made).
  std::string comment;

  /// Writes the table with round-trip precision (%.17g); throws std::runtime_error on I/O failure.
  void Write(const std::string& path) const;
  /// Index of a column by name; throws std::out_of_range when absent.
  std::size_t Column(const std::string& name) const;
};

/// `table` with, after its columns, a second set of the SI columns that study files give in
/// other units, in those units (the units of the study-file keys): a shaft speed
/// `…speed_rad_s` as `…speed_rpm`, an angle `…_rad` as `…_deg`, a temperature deviation
/// `temperature…_K` as `temperature…_degF`. Columns already present are not added twice; the SI
/// columns keep their names, values and positions.
CsvTable WithUserUnits(const CsvTable& table);

/// A matrix as a table: columns col_1 … col_n, one CSV row per matrix row.
CsvTable MatrixTable(const Eigen::MatrixXd& m, const std::string& comment);
/// A matrix as JSON rows ([[m00, m01, …], …]), for results.json.
nlohmann::json MatrixRows(const Eigen::MatrixXd& m);

/// One plot for the renderer (studies/plot/render_plots.py). Fields mirror the script's schema.
struct PlotSpec {
  std::string file;  ///< PNG name inside the output folder
  std::string title;
  /// "line" | "scatter" | "heatmap" | "campbell" | "complex_plane" | "mode_shape" (the
  /// renderer's docstring says what each draws).
  std::string kind{"line"};
  std::string csv;             ///< source CSV name inside the output folder
  std::string x;               ///< column for the x axis
  std::vector<std::string> y;  ///< columns for y (line/scatter), or {y, value} for heatmap
  std::string xlabel, ylabel;
  double x_scale{1.0};              ///< multiply x by this before plotting (SI → display unit)
  std::vector<double> y_scales;     ///< per y column (default 1)
  std::vector<std::string> labels;  ///< legend labels for y columns
  /// matplotlib format strings per y column ("" = default colour cycle), e.g. "k--" for
  /// reference lines such as running-speed orders.
  std::vector<std::string> styles;
  std::string clabel;  ///< colour-bar label (heatmap)
  /// Markers drawn on top: each {"x": .., "y": .., "label": ..} in display units.
  nlohmann::json markers = nlohmann::json::array();
  /// Vertical / horizontal reference lines {"value": .., "label": ..} in display units.
  nlohmann::json vlines = nlohmann::json::array();
  nlohmann::json hlines = nlohmann::json::array();
  bool logy{false};
  bool logx{false};
  /// Heatmap colour range; NaN = from the data. Fixed ranges keep maps of a bounded quantity
  /// (S ∈ [0, 1]) comparable between runs.
  double vmin{std::numeric_limits<double>::quiet_NaN()};
  double vmax{std::numeric_limits<double>::quiet_NaN()};
  /// Heatmap: cells whose value is NaN are drawn light grey and explained by this legend text
  /// (e.g. "not robust: stopped at the first unstable point"); empty = left blank.
  std::string nan_label;
  /// Heatmap of a categorical value: [{"value": 0, "label": "unstable", "color": "#d62728"},
  /// ...]. Drawn with one flat colour per category and a legend listing every category (present
  /// or not), instead of a colour bar. Empty = a continuous map.
  nlohmann::json categories = nlohmann::json::array();
  /// Heatmap of a signed quantity (exponents, margins): a diverging colour map whose neutral
  /// colour is this value (TwoSlopeNorm), each side scaled to its own extreme. NaN = not
  /// diverging.
  double center{std::numeric_limits<double>::quiet_NaN()};
  /// Shaded x ranges {"lo": .., "hi": .., "label": ..} in display units (the operating range).
  nlohmann::json vbands = nlohmann::json::array();
  /// Campbell: forward-index column per `y` branch (> 0 forward, < 0 backward whirl) and
  /// damping-ratio column per branch; points with a damping ratio >= overdamped_ratio are left
  /// out (a branch that is overdamped everywhere is not drawn).
  std::vector<std::string> whirl, damping;
  double overdamped_ratio{std::numeric_limits<double>::quiet_NaN()};
  /// Campbell: running-speed order lines [{"column": "1x_Hz", "label": "1×"}], labelled where
  /// they leave the plot.
  nlohmann::json orders = nlohmann::json::array();
  /// Mode shape: the same modes in the second plane (second panel) and its axis label.
  std::vector<std::string> y2;
  std::string y2label;
  /// Mode shape: positions marked on the shaft axis, {"x": .., "kind": "bearing" | "amb" |
  /// "joint", "label": ..} in display units.
  nlohmann::json stations = nlohmann::json::array();
  /// Line / scatter: the source CSV of each `y` column ("" = `csv`), each table with the `x`
  /// column: series sampled at their own x (two designs' speed sweeps on one plot).
  std::vector<std::string> y_csv;
  /// Heatmap: one panel per distinct value of this column (stacked, one colour scale and bar),
  /// titled by facet_label, a Python format template of the value × facet_scale (e.g.
  /// "load torque {:g} N m"). A marker with a "facet" value (in the column's units) is drawn on
  /// that panel only. Empty: one map of the whole table.
  std::string facet;
  std::string facet_label;  ///< see facet
  double facet_scale{1.0};  ///< see facet
  /// Heatmap: a dot at every sample and the outer cells ending at the outermost samples (the
  /// map covers the sampled box, e.g. no negative misalignment beside a 0° row).
  bool mark_samples{false};
  /// Line / scatter: a symmetric-log y axis, linear within ±this value (most of the axis, with
  /// plain ticks) and logarithmic beyond, so that a few huge values (unstable designs in a
  /// convergence history) leave the rest readable; NaN = the axis as logy says.
  double symlog_y{std::numeric_limits<double>::quiet_NaN()};

  nlohmann::json ToJson() const;
};

/// The output folder of one study run.
class OutputDirectory {
 public:
  /// Creates the folder (and parents) if needed; throws std::runtime_error if it cannot.
  explicit OutputDirectory(std::string path);

  const std::string& path() const { return path_; }
  /// Full path of a file inside the folder.
  std::string File(const std::string& name) const;
  bool Exists(const std::string& name) const;

  /// Writes WithUserUnits(table) as `name` and records it for results.json.
  void WriteTable(const std::string& name, const CsvTable& table);
  /// Records a plot to render.
  void AddPlot(const PlotSpec& plot);
  /// Writes a JSON file (pretty-printed); throws std::runtime_error on failure.
  void WriteJson(const std::string& name, const nlohmann::json& value) const;

  const std::vector<std::string>& tables() const { return tables_; }
  const std::vector<PlotSpec>& plots() const { return plots_; }

 private:
  std::string path_;
  std::vector<std::string> tables_;
  std::vector<PlotSpec> plots_;
};

/// How plots are rendered.
struct PlotOptions {
  /// Interpreter that sees Debian's python3-matplotlib (the first python3 on PATH may not).
  std::string python{"/usr/bin/python3"};
  /// The renderer; empty: look beside the program, then in the source tree.
  std::string script;
  bool enabled{true};
  /// Also write every plot as a vector file beside its PNG: "svg", "pdf", or "" (PNG only).
  std::string vector_format;
  /// Checks the options; names the bad field.
  bool IsValid(std::string* error) const;
};

/// Result of rendering: whether plots were made, or why they were skipped.
struct PlotReport {
  bool rendered{false};
  std::vector<std::string> files;
  std::string message;
};

/// Writes plots.json and runs the renderer on it. Never throws for a missing renderer: the study
/// still succeeds and the report says plots were skipped and why.
PlotReport RenderPlots(const OutputDirectory& out, const PlotOptions& options);

/// The renderer script that would be used (empty when none is found).
std::string FindPlotScript(const PlotOptions& options);

}  // namespace design::study
