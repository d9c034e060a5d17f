#include "design/study/output.h"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <utility>

#include "design/core/error.h"
#include "design/core/units.h"

namespace design::study {

namespace fs = std::filesystem;

void CsvTable::Write(const std::string& path) const {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  std::size_t start = 0;
  while (!comment.empty() && start <= comment.size()) {
    const std::size_t end = comment.find('\n', start);
    const std::string line = comment.substr(start, end == std::string::npos ? end : end - start);
    std::fprintf(f, "# %s\n", line.c_str());
    if (end == std::string::npos) break;
    start = end + 1;
  }
  for (std::size_t c = 0; c < columns.size(); ++c) {
    std::fprintf(f, "%s%s", c ? "," : "", columns[c].c_str());
  }
  std::fputc('\n', f);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) std::fprintf(f, "%s%.17g", c ? "," : "", row[c]);
    std::fputc('\n', f);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path);
}

namespace {

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The user-unit companion of an SI column: its name and the factor from SI, or an empty name.
std::pair<std::string, double> UserUnitColumn(const std::string& c) {
  constexpr double kPi = units::kPi;
  const auto stem = [&](std::size_t tail) { return c.substr(0, c.size() - tail); };
  if (EndsWith(c, "speed_rad_s")) return {stem(6) + "_rpm", 30.0 / kPi};
  if (EndsWith(c, "_rad") && !EndsWith(c, "_Nm_rad") && !EndsWith(c, "_N_m_rad")) {
    return {stem(4) + "_deg", 180.0 / kPi};
  }
  if (c.rfind("temperature", 0) == 0 && EndsWith(c, "_K")) return {stem(2) + "_degF", 9.0 / 5.0};
  return {"", 0.0};
}

}  // namespace

CsvTable WithUserUnits(const CsvTable& table) {
  std::vector<std::pair<std::size_t, std::pair<std::string, double>>> added;  // of column
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    auto companion = UserUnitColumn(table.columns[c]);
    if (companion.first.empty()) continue;
    if (std::find(table.columns.begin(), table.columns.end(), companion.first) !=
        table.columns.end()) {
      continue;
    }
    added.emplace_back(c, std::move(companion));
  }
  if (added.empty()) return table;
  // Appended after the SI columns: a reader by position sees the SI columns where they were.
  CsvTable out = table;
  for (const auto& [c, companion] : added) out.columns.push_back(companion.first);
  for (std::vector<double>& row : out.rows) {
    for (const auto& [c, companion] : added) {
      row.push_back(c < row.size() ? row[c] * companion.second
                                   : std::numeric_limits<double>::quiet_NaN());
    }
  }
  return out;
}

std::size_t CsvTable::Column(const std::string& name) const {
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c] == name) return c;
  }
  throw std::out_of_range("no column " + name);
}

nlohmann::json PlotSpec::ToJson() const {
  nlohmann::json j;
  j["file"] = file;
  j["title"] = title;
  j["kind"] = kind;
  j["csv"] = csv;
  j["x"] = x;
  j["y"] = y;
  j["xlabel"] = xlabel;
  j["ylabel"] = ylabel;
  j["x_scale"] = x_scale;
  j["y_scales"] = y_scales;
  j["labels"] = labels;
  j["styles"] = styles;
  j["clabel"] = clabel;
  j["markers"] = markers;
  j["vlines"] = vlines;
  j["hlines"] = hlines;
  j["logy"] = logy;
  if (logx) j["logx"] = true;
  if (std::isfinite(vmin)) j["vmin"] = vmin;
  if (std::isfinite(vmax)) j["vmax"] = vmax;
  if (!nan_label.empty()) j["nan_label"] = nan_label;
  // The fields below are written only when set, so a plot that does not use them keeps the
  // specification it had.
  if (!categories.empty()) j["categories"] = categories;
  if (std::isfinite(center)) j["center"] = center;
  if (!vbands.empty()) j["vbands"] = vbands;
  if (!whirl.empty()) j["whirl"] = whirl;
  if (!damping.empty()) j["damping"] = damping;
  if (std::isfinite(overdamped_ratio)) j["overdamped_ratio"] = overdamped_ratio;
  if (!orders.empty()) j["orders"] = orders;
  if (!y2.empty()) j["y2"] = y2;
  if (!y2label.empty()) j["y2label"] = y2label;
  if (!stations.empty()) j["stations"] = stations;
  if (!y_csv.empty()) j["y_csv"] = y_csv;
  if (mark_samples) j["mark_samples"] = true;
  if (std::isfinite(symlog_y)) j["symlog_y"] = symlog_y;
  if (!facet.empty()) {
    j["facet"] = facet;
    if (!facet_label.empty()) j["facet_label"] = facet_label;
    if (facet_scale != 1.0) j["facet_scale"] = facet_scale;
  }
  return j;
}

OutputDirectory::OutputDirectory(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  fs::create_directories(path_, ec);
  if (ec || !fs::is_directory(path_)) {
    throw std::runtime_error("cannot create output folder " + path_ + ": " + ec.message());
  }
}

std::string OutputDirectory::File(const std::string& name) const {
  return (fs::path(path_) / name).string();
}

bool OutputDirectory::Exists(const std::string& name) const { return fs::exists(File(name)); }

void OutputDirectory::WriteTable(const std::string& name, const CsvTable& table) {
  WithUserUnits(table).Write(File(name));
  tables_.push_back(name);
}

void OutputDirectory::AddPlot(const PlotSpec& plot) { plots_.push_back(plot); }

void OutputDirectory::WriteJson(const std::string& name, const nlohmann::json& value) const {
  // Write-then-rename so an interrupted write never leaves a torn results file.
  const std::string final_path = File(name);
  const std::string tmp = final_path + ".tmp";
  {
    std::ofstream os(tmp);
    os << value.dump(2) << '\n';
    if (!os) throw std::runtime_error("cannot write " + tmp);
  }
  fs::rename(tmp, final_path);
}

std::string FindPlotScript(const PlotOptions& options) {
  std::vector<std::string> candidates;
  if (!options.script.empty()) candidates.push_back(options.script);
  if (const char* env = std::getenv("DESIGN_PLOT_SCRIPT")) candidates.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back((exe.parent_path() / "render_plots.py").string());
    candidates.push_back((exe.parent_path() / "../share/design/render_plots.py").string());
  }
#ifdef DESIGN_SOURCE_DIR
  candidates.push_back(std::string(DESIGN_SOURCE_DIR) + "/studies/plot/render_plots.py");
#endif
  for (const auto& c : candidates) {
    if (fs::exists(c)) return fs::path(c).lexically_normal().string();
  }
  return {};
}

namespace {
std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

bool PlotOptions::IsValid(std::string* error) const {
  if (!vector_format.empty() && vector_format != "svg" && vector_format != "pdf") {
    if (error)
      *error = "vector_format must be \"svg\", \"pdf\" or empty, not \"" + vector_format + "\"";
    return false;
  }
  return true;
}

PlotReport RenderPlots(const OutputDirectory& out, const PlotOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "PlotOptions." + error);
  PlotReport report;
  if (out.plots().empty()) {
    report.message = "no plots for this study";
    return report;
  }
  nlohmann::json specs = nlohmann::json::array();
  for (const auto& p : out.plots()) specs.push_back(p.ToJson());
  out.WriteJson("plots.json", specs);
  if (!options.enabled) {
    report.message = "plots skipped: disabled (--no-plots); plots.json holds the specifications";
    return report;
  }
  const std::string script = FindPlotScript(options);
  if (script.empty()) {
    report.message = "plots skipped: renderer render_plots.py not found";
    return report;
  }
  if (!fs::exists(options.python)) {
    report.message =
        "plots skipped: " + options.python + " not found (apt-get install python3-matplotlib)";
    return report;
  }
  const std::string probe = ShellQuote(options.python) + " -c 'import matplotlib' >/dev/null 2>&1";
  if (std::system(probe.c_str()) != 0) {
    report.message = "plots skipped: " + options.python +
                     " has no matplotlib (apt-get install python3-matplotlib)";
    return report;
  }
  const std::string log = out.File("plots.log");
  const std::string cmd =
      ShellQuote(options.python) + " " + ShellQuote(script) + " " +
      ShellQuote(out.File("plots.json")) +
      (options.vector_format.empty() ? "" : " --format " + options.vector_format) + " >" +
      ShellQuote(log) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    report.message = "plots failed: see " + log;
    return report;
  }
  for (const auto& p : out.plots()) {
    if (fs::exists(out.File(p.file))) report.files.push_back(p.file);
    if (!options.vector_format.empty()) {
      const std::string vector = fs::path(p.file).replace_extension(options.vector_format).string();
      if (fs::exists(out.File(vector))) report.files.push_back(vector);
    }
  }
  report.rendered = true;
  report.message = std::to_string(report.files.size()) + " plot(s) rendered";
  return report;
}

CsvTable MatrixTable(const Eigen::MatrixXd& m, const std::string& comment) {
  CsvTable t;
  t.comment = comment;
  for (Eigen::Index c = 0; c < m.cols(); ++c) t.columns.push_back("col_" + std::to_string(c + 1));
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    std::vector<double> row(static_cast<std::size_t>(m.cols()));
    for (Eigen::Index c = 0; c < m.cols(); ++c) row[static_cast<std::size_t>(c)] = m(r, c);
    t.rows.push_back(row);
  }
  return t;
}

nlohmann::json MatrixRows(const Eigen::MatrixXd& m) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    j.push_back(row);
  }
  return j;
}

}  // namespace design::study
