#pragma once
// What a study reader asks for. A KeyRecorder attached to a StudyInput
// (StudyInput::AttachRecorder) hears every accessor of every Table of that input: the key, its
// table, the kind of value, the unit, the allowed range or choices and the default. The readers
// that validate files are then also the only description of the files' keys: `design keys KIND`
// runs a kind's reader over its shipped studies and prints what the recorder heard, so the list
// cannot drift from what validation accepts.
//
// A reader asks only for the keys on the path a file takes (one branch of a choice, the keys of an
// optional table the file has), so a recorder knows the keys of the files it heard read, no more.

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace design::study {

/// One request of a reader for one key, as a Table accessor reports it.
struct KeyRequest {
  /// What the accessor reads.
  enum class Type {
    kPresence,  ///< Has(): only whether the key is there (the reader then reads it, or not)
    kNumber,
    kQuantity,             ///< a number with a unit
    kAbsoluteTemperature,  ///< °F, °C or K with the offset
    kNumbers,
    kQuantities,
    kInteger,
    kBoolean,
    kString,
    kChoice,
    kStrings,
    kNumberMatrix,
    kTable,
    kTableArray,
  };

  std::string table;  ///< dotted path of the table, "" for the top level, e.g. "driveline.ambs[2]"
  std::string key;
  Type type{Type::kPresence};
  std::string unit;     ///< what the number is in, e.g. "revolutions per minute"; "" if none
  std::string allowed;  ///< the range or the choices, e.g. "> 0", "[1, 64]", "\"a\", \"b\""
  /// The value used when the key is absent, as a file writes it; nullopt: the reader has none
  /// (required, or optional tables and keys the reader checks for with Has()).
  std::optional<std::string> default_value;
  bool optional_table{false};  ///< an optional table or array of tables (no default value)
  bool present{false};         ///< the file being read has the key
};

/// One key of a study kind: every request the recorder heard for it, merged.
struct KeyEntry {
  std::string table;  ///< dotted path, array entries as "[]": "driveline.ambs[]"
  std::string key;
  std::string type;     ///< "number", "integer", "choice", "table", ... ("or" when several)
  std::string unit;     ///< "" when dimensionless or not a number
  std::string allowed;  ///< "" when anything of the type goes
  /// The default as a file writes it, or "required", or "optional" (checked for, no default).
  std::string default_value;
  /// Unit, range, choices or default differed between requests: they depend on other values of
  /// the file (a segment's length bounds a position, AMB names are a target's choices). The
  /// first request's are shown.
  bool depends_on_file{false};
  /// How many of the files heard had the key (tables: a table never present has no keys listed).
  int files_with_key{0};
};

/// Collects the requests of the readers of one or more files. Owned by the caller and attached
/// to each StudyInput it is to hear (no global state); not thread-safe.
class KeyRecorder {
 public:
  /// Called by Table's accessors.
  void Record(const KeyRequest& request);
  /// Starts the next file: presence counts are per file.
  void StartFile();
  /// Files started so far.
  int files() const { return files_; }
  /// Every key heard, tables in path order ("" first), keys of a table in the order first read.
  std::vector<KeyEntry> Keys() const;

 private:
  struct Heard {
    std::vector<KeyRequest::Type> types;  // typed requests, in the order first seen
    bool presence_checked{false};
    bool required{false};        // a typed request without a default and not an optional table
    bool optional_table{false};  // an optional table or array of tables
    std::optional<std::string> unit, allowed, default_value;  // of the first typed request
    bool depends_on_file{false};
    int files_with_key{0};
    int last_file_present{-1};
    std::size_t order{0};
  };
  std::map<std::pair<std::string, std::string>, Heard> heard_;
  int files_{0};
};

}  // namespace design::study
