#pragma once
// Study files: TOML documents whose keys name their unit (`speed_rpm`, `gap_um`,
// `temperature_deviation_degF`). This header is the only door between a study file and the
// library: values are range-checked in the unit the user wrote and converted to SI here, every
// error names file, line, key, the bad value and what is allowed, and keys nobody read are
// rejected as unknown (with the nearest known key suggested).
//
// A study may include others: a top-level `include = ["../drivelines/ah64.toml"]` (paths
// relative to the including file) merges the included files first, in order, and the including
// file on top (tables merge key by key; any other value, arrays included, is replaced whole).

#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "design/core/error.h"
#include "design/core/units.h"

namespace design::study {

/// A unit as written in a study file: the key's last `_`-separated suffix names it.
struct Unit {
  const char* suffix;       ///< as in the key, e.g. "rpm"
  const char* si_suffix;    ///< the SI key suffix used when echoing, e.g. "rad_s"
  double scale;             ///< SI value = scale × given value (no offsets: see kDegFDeviation)
  const char* description;  ///< for messages, e.g. "revolutions per minute"
};

/// The units the study-file edge understands.
namespace unit {
inline constexpr Unit kMetre{"m", "m", 1.0, "metres"};
inline constexpr Unit kMillimetre{"mm", "m", 1e-3, "millimetres"};
inline constexpr Unit kMicrometre{"um", "m", 1e-6, "micrometres"};
inline constexpr Unit kKilogram{"kg", "kg", 1.0, "kilograms"};
inline constexpr Unit kDensity{"kg_m3", "kg_m3", 1.0, "kilograms per cubic metre"};
inline constexpr Unit kPascal{"Pa", "Pa", 1.0, "pascals"};
inline constexpr Unit kGigapascal{"GPa", "Pa", 1e9, "gigapascals"};
inline constexpr Unit kRadian{"rad", "rad", 1.0, "radians"};
inline constexpr Unit kDegree{"deg", "rad", units::kPi / 180.0, "degrees"};
inline constexpr Unit kRpm{"rpm", "rad_s", 2.0 * units::kPi / 60.0, "revolutions per minute"};
inline constexpr Unit kRadPerSecond{"rad_s", "rad_s", 1.0, "radians per second"};
inline constexpr Unit kHertz{"Hz", "Hz", 1.0, "hertz"};
inline constexpr Unit kSecond{"s", "s", 1.0, "seconds"};
inline constexpr Unit kNewton{"N", "N", 1.0, "newtons"};
inline constexpr Unit kNewtonMetre{"Nm", "Nm", 1.0, "newton metres"};
inline constexpr Unit kAmpere{"A", "A", 1.0, "amperes"};
inline constexpr Unit kAmpPerMillisecond{"A_per_ms", "A_per_s", 1e3, "amperes per millisecond"};
inline constexpr Unit kMillihenry{"mH", "H", 1e-3, "millihenries"};
inline constexpr Unit kOhm{"ohm", "ohm", 1.0, "ohms"};
inline constexpr Unit kVolt{"V", "V", 1.0, "volts"};
inline constexpr Unit kWatt{"W", "W", 1.0, "watts"};
inline constexpr Unit kNewtonPerMetre{"N_m", "N_m", 1.0, "newtons per metre"};
inline constexpr Unit kNewtonSecondPerMetre{"N_s_m", "N_s_m", 1.0, "newton seconds per metre"};
inline constexpr Unit kNewtonMetrePerRadian{"Nm_rad", "Nm_rad", 1.0, "newton metres per radian"};
inline constexpr Unit kKilogramSquareMetre{"kg_m2", "kg_m2", 1.0, "kilogram square metres"};
inline constexpr Unit kKilogramMetre{"kg_m", "kg_m", 1.0, "kilogram metres"};
inline constexpr Unit kGramMillimetre{"g_mm", "kg_m", 1e-6, "gram millimetres"};
/// A temperature *deviation* in °F: a difference, so 1 °F = 5/9 K with no offset.
inline constexpr Unit kDegFDeviation{"degF", "K", 5.0 / 9.0, "degrees Fahrenheit (deviation)"};
/// A relative sensitivity per °F of deviation, in percent: per-kelvin fraction = x/100 × 9/5.
inline constexpr Unit kPercentPerDegF{"percent_per_degF", "per_K", 0.01 * 9.0 / 5.0,
                                      "percent per degree Fahrenheit"};
/// PID gains of an AMB axis (thesis Eq. 4.7): k_p, k_d, k_I.
inline constexpr Unit kAmpPerMetre{"A_m", "A_m", 1.0, "amperes per metre"};
inline constexpr Unit kAmpSecondPerMetre{"A_s_m", "A_s_m", 1.0, "ampere seconds per metre"};
inline constexpr Unit kAmpPerMetreSecond{"A_m_s", "A_m_s", 1.0, "amperes per metre second"};
/// MHAVC effort weights w_eff (Eq. 4.23): length² per current² (the thesis writes µm²/A).
inline constexpr Unit kSquareMetrePerSquareAmpere{"m2_A2", "m2_A2", 1.0,
                                                  "square metres per square ampere"};
inline constexpr Unit kSquareMicrometrePerSquareAmpere{"um2_A2", "m2_A2", 1e-12,
                                                       "square micrometres per square ampere"};
/// A relative change in percent: the fraction is x/100.
inline constexpr Unit kPercent{"percent", "", 0.01, "percent"};
/// A dimensionless number read through the Quantity interface (no key suffix).
inline constexpr Unit kDimensionless{"", "", 1.0, "dimensionless"};
}  // namespace unit

/// An allowed interval, stated in the unit the user writes.
struct Range {
  double min{-1e300};
  double max{1e300};
  bool min_open{false};  ///< true: min itself is not allowed
  bool max_open{false};  ///< true: max itself is not allowed

  static Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range Positive() { return {0.0, 1e300, true, false}; }
  static Range NonNegative() { return {0.0, 1e300, false, false}; }
  static Range Any() { return {}; }
  bool Contains(double x) const;
  std::string ToString() const;
};

/// Where a value was written.
struct SourceLocation {
  std::string file;
  int line{0};
  int column{0};
  std::string ToString() const;  ///< "file:line:column" (or just "file")
};

/// A rejected study file. what() reads "file:line:col: error: <key path>: <message>".
class StudyFileError : public InputError {
 public:
  StudyFileError(SourceLocation where, std::string key_path, std::string message);
  const SourceLocation& where() const { return where_; }
  const std::string& key_path() const { return key_path_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string key_path_;
  std::string message_;
};

class KeyRecorder;
struct KeyRequest;

namespace internal {
struct InputState;
}

/// A read-only view of one table of a study file. Every accessor marks the key as known;
/// values are validated on access and errors thrown as StudyFileError. A Table is a view into
/// its StudyInput and must not outlive it.
class Table {
 public:
  /// True when the key is present (and marks it as a known key of this table).
  bool Has(std::string_view key) const;

  /// A dimensionless number (integers accepted). The key must not carry a unit suffix.
  double Number(std::string_view key, const Range& range) const;
  double Number(std::string_view key, const Range& range, double default_value) const;

  /// A dimensional number: the key must end in `_<unit.suffix>`; range in that unit; returns SI.
  double Quantity(std::string_view key, const Unit& unit, const Range& range) const;
  double Quantity(std::string_view key, const Unit& unit, const Range& range,
                  double default_in_unit) const;
  /// An absolute temperature: the key ends in `_degF`, `_degC` or `_K`; range in that unit;
  /// returns kelvin (with the offset — unlike a deviation, see unit::kDegFDeviation).
  double AbsoluteTemperature(std::string_view key, const Range& range) const;
  double AbsoluteTemperature(std::string_view key, const Range& range,
                             double default_in_unit) const;
  /// An array of dimensional numbers, each in range, count in [min_count, max_count]; SI.
  std::vector<double> Quantities(std::string_view key, const Unit& unit, const Range& range,
                                 std::size_t min_count = 1, std::size_t max_count = 1000000) const;
  /// An array of dimensionless numbers.
  std::vector<double> Numbers(std::string_view key, const Range& range, std::size_t min_count = 1,
                              std::size_t max_count = 1000000) const;

  /// An integer in [min, max].
  long long Integer(std::string_view key, long long min, long long max) const;
  long long Integer(std::string_view key, long long min, long long max,
                    long long default_value) const;
  bool Boolean(std::string_view key, bool default_value) const;
  std::string String(std::string_view key) const;
  std::string String(std::string_view key, const std::string& default_value) const;
  /// A string that must be one of `allowed`.
  std::string Choice(std::string_view key, const std::vector<std::string>& allowed) const;
  std::string Choice(std::string_view key, const std::vector<std::string>& allowed,
                     const std::string& default_value) const;

  /// A required sub-table; an optional one; an array of tables (`[[key]]`).
  Table Subtable(std::string_view key) const;
  std::optional<Table> OptionalSubtable(std::string_view key) const;
  std::vector<Table> TableArray(std::string_view key, std::size_t min_count = 0,
                                std::size_t max_count = 1000000) const;

  /// A rectangular array of arrays of dimensionless numbers (a matrix, row by row).
  std::vector<std::vector<double>> NumberMatrix(std::string_view key, const Range& range) const;
  /// NumberMatrix as an Eigen matrix (rows of equal length; 0 × 0 for an empty array).
  Eigen::MatrixXd Matrix(std::string_view key, const Range& range) const;

  /// An array of strings, each one of `allowed` (empty `allowed`: any string).
  std::vector<std::string> Strings(std::string_view key, const std::vector<std::string>& allowed,
                                   std::size_t min_count = 1,
                                   std::size_t max_count = 1000000) const;

  /// Dotted path of this table from the root, e.g. "layup.plies[2]" ("" for the root).
  const std::string& path() const { return path_; }
  /// True when `key` is present and holds a table (inline or not). It marks the key as known
  /// and refuses nothing: `key = nan` reads as "no table" and passes the unknown-key check. To
  /// branch on an optional table use OptionalSubtable, which refuses a non-table; use IsTable
  /// only where another reader takes the non-table case (ReadAxis: table or array).
  bool IsTable(std::string_view key) const;
  /// Where `key` (or, when absent or empty, this table) was written.
  SourceLocation Location(std::string_view key = {}) const;
  /// Throws StudyFileError for `key` of this table: for checks across several keys.
  [[noreturn]] void Fail(std::string_view key, const std::string& message) const;

 private:
  friend class StudyInput;
  Table(internal::InputState* state, const void* node, std::string path, SourceLocation where);
  // The node of `key` (nullptr if absent); marks the key as known and, unless `presence_only`
  // (Has, IsTable), as read: a value or a table was taken from it (StudyInput::UnreadKeys).
  const void* Find(std::string_view key, bool presence_only = false) const;
  std::string KeyPath(std::string_view key) const;
  void RecordSI(std::string_view key, nlohmann::json value) const;
  // Tells the attached KeyRecorder, if any, what is being read (key_recorder.h).
  bool Recording() const;
  void Report(std::string_view key, const KeyRequest& request) const;

  internal::InputState* state_;
  const void* node_;  // a toml::table owned by state_
  std::string path_;
  SourceLocation where_;  // where the table is declared (its key in the parent)
};

/// A parsed and merged study file.
class StudyInput {
 public:
  StudyInput(StudyInput&&) noexcept;
  StudyInput& operator=(StudyInput&&) noexcept;
  ~StudyInput();

  /// Parses `path` and everything it includes. Throws StudyFileError.
  static StudyInput Load(const std::string& path);
  /// Parses TOML text as if read from `virtual_path` (includes resolve relative to it).
  static StudyInput Parse(std::string_view text, const std::string& virtual_path);
  /// Parses a study file compiled into the library (design/study/embedded_files.h) by its
  /// source-tree path, e.g. "studies/drivelines/ah64_config1.toml"; its includes resolve among
  /// the compiled-in files, and locations name the path. Throws StudyFileError.
  static StudyInput LoadEmbedded(const std::string& path);

  /// The root table.
  Table Root() const;
  /// From now on every accessor of every Table of this input reports what it reads to
  /// `recorder` (nullptr: to nobody). The recorder is the caller's and must outlive the reads.
  void AttachRecorder(KeyRecorder* recorder);
  /// Throws StudyFileError naming the first key no accessor asked for (with a suggestion).
  void CheckAllKnown() const;
  /// Keys of the merged document that a reader only checked for (Has, IsTable) and never read a
  /// value or a table from, as "file:line:col: key.path". Such a key passes CheckAllKnown yet
  /// reaches no model: a reader defect (`amb_pd = nan` was read as "no AMB here" and the bearing
  /// dropped). Empty after a reader that reads what it accepts; the mutation fuzz checks it.
  std::vector<std::string> UnreadKeys() const;
  /// The merged document as JSON (as given by the user, units as written).
  nlohmann::json AsGiven() const;
  /// Every value read so far, converted to SI, keyed by the SI key (e.g. "speed_rad_s").
  nlohmann::json AsSI() const;
  /// Files read, the study first, then includes in order.
  std::vector<std::string> Files() const;
  /// One line per array of tables an including file replaced whole (e.g. its [[constraints]]
  /// over the included file's non-empty list), "file:line:column: [[key]] replaces the N
  /// included entries (...)": what a user adding one entry may not have meant.
  std::vector<std::string> IncludeNotes() const;
  /// A stable 64-bit hash (hex) of the merged document: equal inputs, equal hash.
  std::string Hash() const;

 private:
  explicit StudyInput(std::unique_ptr<internal::InputState> state);
  std::unique_ptr<internal::InputState> state_;
};

}  // namespace design::study
