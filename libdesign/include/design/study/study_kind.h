#pragma once
// A study kind turns a validated study file into results. Kinds are plain objects collected in a
// StudyRegistry value (no global registration): `BuiltinStudies()` lists the toolkit's own, and a
// user program can add its own kinds to a registry of its own.

#include <memory>
#include <string>
#include <vector>

#include "design/study/input.h"
#include "design/study/run_context.h"

namespace design::study {

/// How a study run ended.
struct StudyStatus {
  enum class Code {
    kComplete,  ///< all results written
    kPartial,   ///< a shard or an interrupted run: journals written, finish with --resume/merge
  };
  Code code{Code::kComplete};
  std::string message;
};

/// A study whose inputs have been read and validated; immutable, runnable.
class PreparedStudy {
 public:
  virtual ~PreparedStudy() = default;
  /// Computes and writes the results. Throws only for I/O failures or bugs.
  virtual StudyStatus Run(RunContext& context) const = 0;
};

/// A kind of study (`kind = "laminate"` in a study file).
class StudyKind {
 public:
  virtual ~StudyKind() = default;
  virtual std::string name() const = 0;
  /// One line: what the study computes.
  virtual std::string summary() const = 0;
  /// What a study file of this kind must and may contain (several lines).
  virtual std::string needs() const = 0;
  /// Reads everything the study needs from `root`, validating as it goes (StudyFileError).
  virtual std::unique_ptr<PreparedStudy> Prepare(const Table& root) const = 0;
};

/// A set of study kinds, by name.
class StudyRegistry {
 public:
  /// Adds a kind; throws std::invalid_argument when the name is taken.
  void Add(std::unique_ptr<StudyKind> kind);
  /// The kind called `name`, or nullptr.
  const StudyKind* Find(const std::string& name) const;
  std::vector<const StudyKind*> kinds() const;
  std::vector<std::string> names() const;

 private:
  std::vector<std::unique_ptr<StudyKind>> kinds_;
};

/// The study kinds shipped with the toolkit.
StudyRegistry BuiltinStudies();

}  // namespace design::study
