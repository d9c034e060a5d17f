#include "design/study/input.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/vfs.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "design/study/embedded_files.h"
#include "design/study/key_recorder.h"

namespace design::study {

namespace fs = std::filesystem;

namespace {

// Bounds of what the loader reads (see ReadStudyText).
constexpr std::size_t kMaxIncludeDepth = 32;                      // files in one include chain
constexpr std::uintmax_t kMaxStudyFileBytes = 16u * 1024 * 1024;  // 16 MiB per file
constexpr long kProcSuperMagic = 0x9fa0;                          // statfs f_type of /proc
constexpr long kSysfsMagic = 0x62656572;                          // and of /sys
// Longest value echoed back in a message: a megabyte string must not become a megabyte error.
constexpr std::size_t kMaxEchoChars = 80;

// `text` as echoed in a message: at most kMaxEchoChars, with NUL and control characters shown
// as escapes so the message stays one readable line.
std::string EchoValue(std::string_view text, std::size_t max_chars = kMaxEchoChars) {
  std::string out;
  std::size_t shown = 0;
  for (; shown < text.size() && out.size() < max_chars; ++shown) {
    const unsigned char c = static_cast<unsigned char>(text[shown]);
    if (c < 0x20 || c == 0x7f) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\x%02x", c);
      out += esc;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (shown < text.size()) {
    out += "... (" + std::to_string(text.size()) + " characters)";
  }
  return out;
}

// A file name as echoed in a message: whole up to 240 characters, else its head and its tail
// (the tail names the file).
std::string EchoPath(const std::string& path) {
  if (path.size() <= 240) return EchoValue(path, 1000);
  return EchoValue(path.substr(0, 80)) + "..." + EchoValue(path.substr(path.size() - 80)) + " (" +
         std::to_string(path.size()) + " characters)";
}

std::string FormatNumber(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

SourceLocation LocationOf(const toml::source_region& region, const std::string& fallback_file) {
  SourceLocation loc;
  loc.file = region.path ? *region.path : fallback_file;
  loc.line = static_cast<int>(region.begin.line);
  loc.column = static_cast<int>(region.begin.column);
  return loc;
}

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string TypeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date/time";
  }
}

std::string Render(const toml::node& n) {
  std::ostringstream os;
  if (auto s = n.as_string()) {
    os << '"' << EchoValue(s->get()) << '"';
  } else if (auto d = n.as_floating_point()) {
    os << FormatNumber(d->get());
  } else if (auto i = n.as_integer()) {
    os << i->get();
  } else if (auto b = n.as_boolean()) {
    os << (b->get() ? "true" : "false");
  } else {
    os << TypeName(n);
  }
  return os.str();
}

// The `name` of every entry of an array of tables, or nullopt if one has none (or it is not a
// string).
std::optional<std::vector<std::string>> EntryNames(const toml::array& a) {
  std::vector<std::string> names;
  for (const toml::node& n : a) {
    const toml::table* t = n.as_table();
    if (t == nullptr) return std::nullopt;
    const toml::node* name = t->get("name");
    if (name == nullptr || !name->is_string()) return std::nullopt;
    names.push_back(name->as_string()->get());
  }
  return names;
}

void MergeInto(toml::table& base, const toml::table& top, std::vector<std::string>* notes);

// `top` over `base`, both arrays of named tables: an entry of `top` merges key by key into the
// entry of `base` with its name, or is appended when no entry has it; `remove = true` in an
// entry of `top` deletes the entry of that name.
void MergeNamedEntries(toml::array& base, const toml::array& top,
                       const std::vector<std::string>& base_names, const std::string& key) {
  std::vector<std::string> names = base_names;
  for (const toml::node& n : top) {
    const toml::table& entry = *n.as_table();
    const std::string name = entry.get("name")->as_string()->get();
    const auto at = std::find(names.begin(), names.end(), name);
    const toml::node* remove = entry.get("remove");
    if (remove != nullptr) {
      const std::optional<bool> yes = remove->value<bool>();
      if (!yes) {
        throw StudyFileError(LocationOf(remove->source(), ""), key + ".remove",
                             "must be true or false, not " + TypeName(*remove));
      }
      if (*yes) {
        if (at == names.end()) {
          throw StudyFileError(
              LocationOf(remove->source(), ""), key + ".remove",
              "no included [[" + key + "]] entry is named \"" + EchoValue(name) + "\"");
        }
        base.erase(base.begin() + (at - names.begin()));
        names.erase(at);
        continue;
      }
    }
    toml::table merged_entry = entry;
    merged_entry.erase("remove");
    if (at == names.end()) {
      base.push_back(std::move(merged_entry));
      names.push_back(name);
    } else {
      MergeInto(*base[static_cast<std::size_t>(at - names.begin())].as_table(), merged_entry,
                nullptr);
    }
  }
}

// Deep merge: `top` over `base`. Tables merge key by key; arrays of tables whose entries all
// have a `name` (on both sides) merge entry by entry (MergeNamedEntries); everything else is
// replaced. An array of tables replacing a non-empty one (a file's [[constraints]] over an
// included file's) is easily mistaken for an addition: it is said in `notes` (if not null).
void MergeInto(toml::table& base, const toml::table& top, std::vector<std::string>* notes) {
  for (auto&& [key, node] : top) {
    toml::node* existing = base.get(key);
    if (node.is_table()) {
      if (existing && existing->is_table()) {
        MergeInto(*existing->as_table(), *node.as_table(), notes);
        continue;
      }
    }
    if (existing && existing->is_array_of_tables() && node.is_array_of_tables()) {
      const auto base_names = EntryNames(*existing->as_array());
      if (base_names && EntryNames(*node.as_array())) {
        MergeNamedEntries(*existing->as_array(), *node.as_array(), *base_names,
                          std::string(key.str()));
        continue;
      }
      const std::size_t replaced = existing->as_array()->size();
      if (notes != nullptr && replaced > 0) {
        notes->push_back(LocationOf(node.source(), "").ToString() + ": [[" +
                         std::string(key.str()) + "]] replaces the " + std::to_string(replaced) +
                         " included entr" + (replaced == 1 ? "y" : "ies") +
                         " (arrays of tables without names are replaced whole, not extended)");
      }
    }
    // Erase first: insert_or_assign would keep the existing key, and with it the location of
    // the included file's line, so that an error in the overriding value would point there.
    if (existing) base.erase(key.str());
    base.insert(key, node);
  }
}

}  // namespace

namespace internal {

struct InputState {
  toml::table doc;
  std::string main_file;
  std::vector<std::string> files;
  // Where an including file replaced an included array of tables whole (MergeInto).
  std::vector<std::string> include_notes;
  // Keys each table was asked for (present or not): the allowed keys, for unknown-key checks.
  std::map<const toml::table*, std::set<std::string, std::less<>>> asked;
  // Keys a value or a table was read from (not only checked for): StudyInput::UnreadKeys.
  std::map<const toml::table*, std::set<std::string, std::less<>>> read;
  nlohmann::json si = nlohmann::json::object();
  // Hears what the readers ask for (design keys); nullptr when nobody listens.
  KeyRecorder* recorder{nullptr};
  // > 0 while an accessor that has reported calls another accessor for the same key (a
  // default overload reading through the required one): the inner call is not a request.
  int quiet{0};
  // Includes resolve among the compiled-in files (LoadEmbedded), not on the file system.
  bool embedded{false};

  toml::table LoadRecursive(const fs::path& path, std::vector<std::string>& stack,
                            const SourceLocation& included_from);
  toml::table FromText(std::string_view text, const std::string& path,
                       std::vector<std::string>& stack);
};

toml::table InputState::FromText(std::string_view text, const std::string& path,
                                 std::vector<std::string>& stack) {
  toml::table own;
  try {
    own = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw StudyFileError(LocationOf(e.source(), path), "",
                         "not valid TOML: " + std::string(e.description()));
  }
  files.push_back(path);
  toml::table merged;
  if (auto* inc = own.get("include")) {
    std::vector<std::pair<std::string, SourceLocation>> includes;
    auto add = [&](const toml::node& n) {
      if (!n.is_string()) {
        throw StudyFileError(LocationOf(n.source(), path), "include",
                             "must be a file name or an array of file names, not " + TypeName(n));
      }
      const std::string& name = n.as_string()->get();
      if (name.find('\0') != std::string::npos) {
        throw StudyFileError(LocationOf(n.source(), path), "include",
                             "the file name \"" + EchoValue(name) + "\" holds a NUL character");
      }
      if (name.empty()) {
        throw StudyFileError(LocationOf(n.source(), path), "include", "the file name is empty");
      }
      includes.emplace_back(name, LocationOf(n.source(), path));
    };
    if (auto* arr = inc->as_array()) {
      for (auto& n : *arr) add(n);
    } else {
      add(*inc);
    }
    const fs::path dir = fs::path(path).parent_path();
    for (const auto& [name, where] : includes) {
      toml::table sub = LoadRecursive(dir / name, stack, where);
      MergeInto(merged, sub, &include_notes);
    }
    own.erase("include");
  }
  MergeInto(merged, own, &include_notes);
  return merged;
}

namespace {

// The loader reads only what a person could have written: a regular file on a real file
// system, of a size a study file can have. Anything else (a folder, a FIFO, /dev/zero,
// /proc/self/mem) used to read as empty, block forever or read without end.
std::string ReadStudyText(const std::string& name, const SourceLocation& included_from) {
  const std::string key = included_from.line ? "include" : "";
  auto fail = [&](const std::string& why) -> void {
    throw StudyFileError(included_from, key,
                         "cannot read study file " + EchoPath(name) + ": " + why);
  };
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below.
  const int fd = ::open(name.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) fail(std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail(std::strerror(errno));
  if (S_ISDIR(st.st_mode)) fail("it is a folder, not a file");
  if (!S_ISREG(st.st_mode)) fail("not a regular file (a device, FIFO or socket)");
  struct statfs fsinfo {};
  if (::fstatfs(fd, &fsinfo) == 0 &&
      (fsinfo.f_type == kProcSuperMagic || fsinfo.f_type == kSysfsMagic)) {
    fail("a /proc or /sys entry is not a study file");
  }
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxStudyFileBytes) {
    fail("it has " + std::to_string(st.st_size) + " bytes; a study file may have at most " +
         std::to_string(kMaxStudyFileBytes) + " (16 MiB)");
  }
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t got = ::read(fd, buf, sizeof buf);
    if (got < 0) {
      if (errno == EINTR) continue;
      fail(std::strerror(errno));
    }
    if (got == 0) break;
    text.append(buf, static_cast<std::size_t>(got));
    // A file growing while it is read must not get past the limit either.
    if (text.size() > kMaxStudyFileBytes) fail("it is larger than 16 MiB");
  }
  return text;
}

// A compiled-in study file by its source-tree path.
std::string EmbeddedStudyText(const std::string& name, const SourceLocation& included_from) {
  for (const EmbeddedFile& f : EmbeddedStudyFiles()) {
    if (f.path == name) return std::string(f.text);
  }
  throw StudyFileError(included_from, included_from.line ? "include" : "",
                       "no study file " + EchoPath(name) + " is compiled into the library");
}

std::string Chain(const std::vector<std::string>& stack, const std::string& last) {
  std::string s;
  for (const auto& f : stack) s += EchoPath(f) + " -> ";
  return s + EchoPath(last);
}

}  // namespace

toml::table InputState::LoadRecursive(const fs::path& path, std::vector<std::string>& stack,
                                      const SourceLocation& included_from) {
  const std::string name = path.lexically_normal().string();
  std::error_code ec;
  const std::string canonical = embedded ? name : fs::weakly_canonical(path, ec).string();
  if (std::find(stack.begin(), stack.end(), canonical) != stack.end()) {
    throw StudyFileError(included_from, "include",
                         "includes itself (cycle through " + EchoPath(name) + ")");
  }
  if (stack.size() >= kMaxIncludeDepth) {
    throw StudyFileError(included_from, "include",
                         "includes are nested more than " + std::to_string(kMaxIncludeDepth) +
                             " deep: " + Chain(stack, name));
  }
  const std::string text =
      embedded ? EmbeddedStudyText(name, included_from) : ReadStudyText(name, included_from);
  stack.push_back(canonical);
  toml::table result = FromText(text, name, stack);
  stack.pop_back();
  return result;
}

}  // namespace internal

// ---------------------------------------------------------------- Range / location / error

bool Range::Contains(double x) const {
  if (!std::isfinite(x)) return false;
  if (min_open ? !(x > min) : !(x >= min)) return false;
  if (max_open ? !(x < max) : !(x <= max)) return false;
  return true;
}

std::string Range::ToString() const {
  const bool has_min = min > -1e299;
  const bool has_max = max < 1e299;
  if (has_min && !has_max) return std::string(min_open ? "> " : ">= ") + FormatNumber(min);
  if (!has_min && has_max) return std::string(max_open ? "< " : "<= ") + FormatNumber(max);
  if (!has_min && !has_max) return "any finite number";
  return std::string(min_open ? "(" : "[") + FormatNumber(min) + ", " + FormatNumber(max) +
         (max_open ? ")" : "]");
}

std::string SourceLocation::ToString() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

StudyFileError::StudyFileError(SourceLocation where, std::string key_path, std::string message)
    : InputError(where.ToString() + ": error: " + (key_path.empty() ? "" : key_path + ": ") +
                 message),
      where_(std::move(where)),
      key_path_(std::move(key_path)),
      message_(std::move(message)) {}

// ---------------------------------------------------------------- Table

namespace {
const toml::table& AsTable(const void* p) { return *static_cast<const toml::table*>(p); }

// While alive, accessors do not report to the recorder (see InputState::quiet).
class QuietReads {
 public:
  explicit QuietReads(internal::InputState* state) : state_(state) { ++state_->quiet; }
  QuietReads(const QuietReads&) = delete;
  QuietReads& operator=(const QuietReads&) = delete;
  ~QuietReads() { --state_->quiet; }

 private:
  internal::InputState* state_;
};

KeyRequest Request(KeyRequest::Type type, std::string unit, std::string allowed,
                   std::optional<std::string> default_value = std::nullopt) {
  KeyRequest r;
  r.type = type;
  r.unit = std::move(unit);
  r.allowed = std::move(allowed);
  r.default_value = std::move(default_value);
  return r;
}

std::string Quoted(const std::string& s) { return "\"" + s + "\""; }

// "[lo, hi]" with an unbounded side written as ">= lo" / "<= hi".
std::string IntegerRange(long long min, long long max) {
  constexpr long long kUnbounded = 1000000000000LL;
  if (max >= kUnbounded && min <= -kUnbounded) return "";
  if (max >= kUnbounded) return ">= " + std::to_string(min);
  if (min <= -kUnbounded) return "<= " + std::to_string(max);
  return "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
}

// "2 to 5 entries" for an array whose count is bounded, "" when any non-empty count goes.
std::string Count(std::size_t min_count, std::size_t max_count) {
  if (min_count <= 1 && max_count >= 1000000) return "";
  if (max_count >= 1000000) return ">= " + std::to_string(min_count) + " entries";
  if (min_count == max_count) return std::to_string(min_count) + " entries";
  return std::to_string(min_count) + " to " + std::to_string(max_count) + " entries";
}

std::string Joined(const std::string& a, const std::string& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return a + "; " + b;
}

bool EndsWithUnit(std::string_view key, std::string_view suffix) {
  return key.size() > suffix.size() + 1 && key.substr(key.size() - suffix.size()) == suffix &&
         key[key.size() - suffix.size() - 1] == '_';
}

// The unit of an absolute temperature key, from its suffix (as AbsoluteTemperature reads it).
std::string AbsoluteTemperatureUnit(std::string_view key) {
  if (EndsWithUnit(key, "degF")) return "degrees Fahrenheit (absolute)";
  if (EndsWithUnit(key, "degC")) return "degrees Celsius";
  return "kelvin";
}
}  // namespace

bool Table::Recording() const { return state_->recorder != nullptr && state_->quiet == 0; }

void Table::Report(std::string_view key, const KeyRequest& request) const {
  KeyRequest r = request;
  r.table = path_;
  r.key = std::string(key);
  r.present = AsTable(node_).get(r.key) != nullptr;
  state_->recorder->Record(r);
}

Table::Table(internal::InputState* state, const void* node, std::string path, SourceLocation where)
    : state_(state), node_(node), path_(std::move(path)), where_(std::move(where)) {}

bool Table::IsTable(std::string_view key) const {
  const auto* n = static_cast<const toml::node*>(Find(key, /*presence_only=*/true));
  return n && n->is_table();
}

const void* Table::Find(std::string_view key, bool presence_only) const {
  const auto& t = AsTable(node_);
  state_->asked[&t].insert(std::string(key));
  if (!presence_only) state_->read[&t].insert(std::string(key));
  return t.get(key);
}

std::string Table::KeyPath(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  return path_ + "." + std::string(key);
}

SourceLocation Table::Location(std::string_view key) const {
  const auto& t = AsTable(node_);
  if (!key.empty()) {
    for (auto&& [k, v] : t) {
      if (k.str() == key) return LocationOf(k.source(), state_->main_file);
    }
  }
  const SourceLocation own = LocationOf(t.source(), state_->main_file);
  return own.line > 0 ? own : where_;
}

void Table::Fail(std::string_view key, const std::string& message) const {
  std::string m = message;
  // A required key that is missing is often one that is misspelt: name the nearest key the
  // table does have (the unknown-key check, which would say so, runs only after reading).
  if (message.rfind("required ", 0) == 0 && !key.empty()) {
    std::string best;
    std::size_t best_d = 1000;
    for (auto&& [k, v] : *static_cast<const toml::table*>(node_)) {
      const std::string_view have = k.str();
      if (have == key) continue;
      const std::size_t d = EditDistance(have, key);
      if (d < best_d) best_d = d, best = std::string(have);
    }
    if (!best.empty() && best_d <= std::max<std::size_t>(3, key.size() / 3)) {
      m += "; the table has \"" + EchoValue(best) + "\": a misspelling of \"" + std::string(key) +
           "\"?";
      // Point at the near miss: that line is where the fix goes.
      throw StudyFileError(Location(best), KeyPath(key), m);
    }
  }
  // A message from the library may echo a user's value whole (a name of a megabyte): bounded
  // here, for every reader, at a character boundary.
  constexpr std::size_t kMaxMessageBytes = 1500;
  if (m.size() > kMaxMessageBytes) {
    std::size_t cut = kMaxMessageBytes - 100;
    while (cut > 0 && (static_cast<unsigned char>(m[cut]) & 0xC0) == 0x80) --cut;
    m = m.substr(0, cut) + "… (" + std::to_string(m.size() - cut) + " more bytes)";
  }
  throw StudyFileError(Location(key), KeyPath(key), m);
}

void Table::RecordSI(std::string_view key, nlohmann::json value) const {
  state_->si[KeyPath(key)] = std::move(value);
}

bool Table::Has(std::string_view key) const {
  if (Recording()) Report(key, KeyRequest{});
  return Find(key, /*presence_only=*/true) != nullptr;
}

namespace {
// Reads a number node or fails with a message naming the key, what was there and the range.
double ReadNumber(const Table& table, std::string_view key, const toml::node& n, const Range& range,
                  const char* unit_description) {
  double x;
  if (auto i = n.as_integer()) {
    x = static_cast<double>(i->get());
  } else if (auto d = n.as_floating_point()) {
    x = d->get();
  } else {
    table.Fail(key, "expected a number, found " + TypeName(n) + " " + Render(n));
  }
  if (!range.Contains(x)) {
    table.Fail(key, "value " + Render(n) + " is out of range: allowed " + range.ToString() +
                        (unit_description ? std::string(" (") + unit_description + ")" : ""));
  }
  return x;
}
}  // namespace

double Table::Number(std::string_view key, const Range& range) const {
  if (Recording()) Report(key, Request(KeyRequest::Type::kNumber, "", range.ToString()));
  const auto* n = static_cast<const toml::node*>(Find(key));
  if (!n) Fail(key, "required key is missing (a number, allowed " + range.ToString() + ")");
  const double x = ReadNumber(*this, key, *n, range, nullptr);
  RecordSI(key, x);
  return x;
}

double Table::Number(std::string_view key, const Range& range, double default_value) const {
  if (Recording()) {
    Report(key,
           Request(KeyRequest::Type::kNumber, "", range.ToString(), FormatNumber(default_value)));
  }
  const QuietReads quiet(state_);
  if (!Has(key)) {
    RecordSI(key, default_value);
    return default_value;
  }
  return Number(key, range);
}

double Table::Quantity(std::string_view key, const Unit& unit, const Range& range) const {
  DESIGN_DEMAND(EndsWithUnit(key, unit.suffix));
  if (Recording())
    Report(key, Request(KeyRequest::Type::kQuantity, unit.description, range.ToString()));
  const auto* n = static_cast<const toml::node*>(Find(key));
  if (!n) {
    Fail(key, std::string("required key is missing (a number in ") + unit.description +
                  ", allowed " + range.ToString() + ")");
  }
  const double si = unit.scale * ReadNumber(*this, key, *n, range, unit.description);
  std::string si_key(key.substr(0, key.size() - std::string_view(unit.suffix).size()));
  RecordSI(si_key + unit.si_suffix, si);
  return si;
}

double Table::Quantity(std::string_view key, const Unit& unit, const Range& range,
                       double default_in_unit) const {
  if (Recording()) {
    Report(key, Request(KeyRequest::Type::kQuantity, unit.description, range.ToString(),
                        FormatNumber(default_in_unit)));
  }
  const QuietReads quiet(state_);
  if (!Has(key)) {
    std::string si_key(key.substr(0, key.size() - std::string_view(unit.suffix).size()));
    RecordSI(si_key + unit.si_suffix, unit.scale * default_in_unit);
    return unit.scale * default_in_unit;
  }
  return Quantity(key, unit, range);
}

namespace {
double ToKelvin(std::string_view key, double x) {
  if (EndsWithUnit(key, "degF")) return (x - 32.0) * 5.0 / 9.0 + 273.15;
  if (EndsWithUnit(key, "degC")) return x + 273.15;
  return x;
}
std::string KelvinKey(std::string_view key) {
  const std::size_t cut = key.rfind('_');
  return std::string(key.substr(0, cut)) + "_K";
}
}  // namespace

double Table::AbsoluteTemperature(std::string_view key, const Range& range) const {
  DESIGN_DEMAND(EndsWithUnit(key, "degF") || EndsWithUnit(key, "degC") || EndsWithUnit(key, "K"));
  if (Recording()) {
    Report(key, Request(KeyRequest::Type::kAbsoluteTemperature, AbsoluteTemperatureUnit(key),
                        range.ToString()));
  }
  const auto* n = static_cast<const toml::node*>(Find(key));
  if (!n)
    Fail(key,
         "required key is missing (an absolute temperature, allowed " + range.ToString() + ")");
  const double k = ToKelvin(key, ReadNumber(*this, key, *n, range, "absolute temperature"));
  if (!(k > 0)) Fail(key, "is below absolute zero");
  RecordSI(KelvinKey(key), k);
  return k;
}

double Table::AbsoluteTemperature(std::string_view key, const Range& range,
                                  double default_in_unit) const {
  if (Recording()) {
    Report(key, Request(KeyRequest::Type::kAbsoluteTemperature, AbsoluteTemperatureUnit(key),
                        range.ToString(), FormatNumber(default_in_unit)));
  }
  const QuietReads quiet(state_);
  if (!Has(key)) {
    const double k = ToKelvin(key, default_in_unit);
    RecordSI(KelvinKey(key), k);
    return k;
  }
  return AbsoluteTemperature(key, range);
}

std::vector<double> Table::Numbers(std::string_view key, const Range& range, std::size_t min_count,
                                   std::size_t max_count) const {
  if (Recording()) {
    Report(key, Request(KeyRequest::Type::kNumbers, "",
                        Joined(range.ToString(), Count(min_count, max_count))));
  }
  const auto* n = static_cast<const toml::node*>(Find(key));
  if (!n) Fail(key, "required key is missing (an array of numbers)");
  const auto* arr = n->as_array();
  if (!arr) Fail(key, "expected an array of numbers, found " + TypeName(*n));
  if (arr->size() < min_count || arr->size() > max_count) {
    Fail(key, "has " + std::to_string(arr->size()) + " entries: allowed " +
                  std::to_string(min_count) + " to " + std::to_string(max_count));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto& e = *arr->get(i);
    if (!e.is_number()) {
      Fail(key, "entry " + std::to_string(i) + " is " + TypeName(e) + ", expected a number");
    }
    const double x =
        e.is_integer() ? static_cast<double>(e.as_integer()->get()) : e.as_floating_point()->get();
    if (!range.Contains(x)) {
      Fail(key, "entry " + std::to_string(i) + " = " + Render(e) + " is out of range: allowed " +
                    range.ToString());
    }
    out.push_back(x);
  }
  RecordSI(key, out);
  return out;
}

std::vector<double> Table::Quantities(std::string_view key, const Unit& unit, const Range& range,
                                      std::size_t min_count, std::size_t max_count) const {
  DESIGN_DEMAND(EndsWithUnit(key, unit.suffix));
  if (Recording()) {
    Report(key, Request(KeyRequest::Type::kQuantities, unit.description,
                        Joined(range.ToString(), Count(min_count, max_count))));
  }
  const QuietReads quiet(state_);
  std::vector<double> v = Numbers(key, range, min_count, max_count);
  for (double& x : v) x *= unit.scale;
  state_->si.erase(KeyPath(key));
  std::string si_key(key.substr(0, key.size() - std::string_view(unit.suffix).size()));
  RecordSI(si_key + unit.si_suffix, v);
  return v;
}

long long Table::Integer(std::string_view key, long long min, long long max) const {
  if (Recording()) Report(key, Request(KeyRequest::Type::kInteger, "", IntegerRange(min, max)));
  const auto* n = static_cast<const toml::node*>(Find(key));
  const std::string allowed =
      "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!n) Fail(key, "required key is missing (" + allowed + ")");
  if (!n->is_integer())
    Fail(key, "expected " + allowed + ", found " + TypeName(*n) + " " + Render(*n));
  const long long v = n->as_integer()->get();
  if (v < min || v > max)
    Fail(key, "value " + std::to_string(v) + " is out of range: allowed " + allowed);
  RecordSI(key, v);
  return v;
}

long long Table::Integer(std::string_view key, long long min, long long max,
                         long long default_value) const {
  if (Recording()) {
    Report(key, Request(KeyRequest::Type::kInteger, "", IntegerRange(min, max),
                        std::to_string(default_value)));
  }
  const QuietReads quiet(state_);
  if (!Has(key)) {
    RecordSI(key, default_value);
    return default_value;
  }
  return Integer(key, min, max);
}

bool Table::Boolean(std::string_view key, bool default_value) const {
  if (Recording()) {
    Report(key, Request(KeyRequest::Type::kBoolean, "", "true, false",
                        default_value ? "true" : "false"));
  }
  const auto* n = static_cast<const toml::node*>(Find(key));
  bool v = default_value;
  if (n) {
    if (!n->is_boolean())
      Fail(key, "expected true or false, found " + TypeName(*n) + " " + Render(*n));
    v = n->as_boolean()->get();
  }
  RecordSI(key, v);
  return v;
}

std::string Table::String(std::string_view key) const {
  if (Recording()) Report(key, Request(KeyRequest::Type::kString, "", ""));
  const auto* n = static_cast<const toml::node*>(Find(key));
  if (!n) Fail(key, "required key is missing (a string)");
  if (!n->is_string()) Fail(key, "expected a string, found " + TypeName(*n) + " " + Render(*n));
  std::string v = n->as_string()->get();
  // A NUL would cut the string wherever it meets C (file names, CSV headers, plot labels).
  if (v.find('\0') != std::string::npos)
    Fail(key, "\"" + EchoValue(v) + "\" holds a NUL character (\\u0000)");
  RecordSI(key, v);
  return v;
}

std::string Table::String(std::string_view key, const std::string& default_value) const {
  if (Recording()) Report(key, Request(KeyRequest::Type::kString, "", "", Quoted(default_value)));
  const QuietReads quiet(state_);
  if (!Has(key)) {
    RecordSI(key, default_value);
    return default_value;
  }
  return String(key);
}

namespace {
std::string JoinQuoted(const std::vector<std::string>& v) {
  std::string s;
  // Allowed values can come from the file (load case, segment names): cut each like any echo.
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", \"" : "\"") + EchoValue(v[i]) + "\"";
  return s;
}
}  // namespace

std::string Table::Choice(std::string_view key, const std::vector<std::string>& allowed) const {
  if (Recording()) Report(key, Request(KeyRequest::Type::kChoice, "", JoinQuoted(allowed)));
  const auto* n = static_cast<const toml::node*>(Find(key));
  if (!n) Fail(key, "required key is missing (one of " + JoinQuoted(allowed) + ")");
  if (!n->is_string())
    Fail(key, "expected one of " + JoinQuoted(allowed) + ", found " + TypeName(*n));
  const std::string v = n->as_string()->get();
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    Fail(key, "\"" + EchoValue(v) + "\" is not allowed: one of " + JoinQuoted(allowed));
  }
  RecordSI(key, v);
  return v;
}

std::string Table::Choice(std::string_view key, const std::vector<std::string>& allowed,
                          const std::string& default_value) const {
  if (Recording()) {
    Report(key, Request(KeyRequest::Type::kChoice, "", JoinQuoted(allowed), Quoted(default_value)));
  }
  const QuietReads quiet(state_);
  if (!Has(key)) {
    RecordSI(key, default_value);
    return default_value;
  }
  return Choice(key, allowed);
}

Eigen::MatrixXd Table::Matrix(std::string_view key, const Range& range) const {
  const std::vector<std::vector<double>> rows = NumberMatrix(key, range);
  if (rows.empty()) return Eigen::MatrixXd(0, 0);
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                    static_cast<Eigen::Index>(rows.front().size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < rows[r].size(); ++c) {
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
    }
  }
  return m;
}

std::vector<std::vector<double>> Table::NumberMatrix(std::string_view key,
                                                     const Range& range) const {
  if (Recording()) Report(key, Request(KeyRequest::Type::kNumberMatrix, "", range.ToString()));
  const auto* n = static_cast<const toml::node*>(Find(key));
  if (!n) Fail(key, "required key is missing (a matrix: an array of rows)");
  const auto* rows = n->as_array();
  if (!rows || rows->empty()) Fail(key, "expected a non-empty array of rows [[...], [...]]");
  std::vector<std::vector<double>> out;
  for (std::size_t r = 0; r < rows->size(); ++r) {
    const auto* row = rows->get(r)->as_array();
    if (!row) Fail(key, "row " + std::to_string(r) + " is not an array of numbers");
    std::vector<double> values;
    for (std::size_t c = 0; c < row->size(); ++c) {
      const auto& e = *row->get(c);
      if (!e.is_number()) {
        Fail(key, "entry (" + std::to_string(r) + ", " + std::to_string(c) + ") is " + TypeName(e) +
                      ", expected a number");
      }
      const double x = e.is_integer() ? static_cast<double>(e.as_integer()->get())
                                      : e.as_floating_point()->get();
      if (!range.Contains(x)) {
        Fail(key, "entry (" + std::to_string(r) + ", " + std::to_string(c) + ") = " + Render(e) +
                      " is out of range: allowed " + range.ToString());
      }
      values.push_back(x);
    }
    if (!out.empty() && values.size() != out.front().size()) {
      Fail(key, "row " + std::to_string(r) + " has " + std::to_string(values.size()) +
                    " entries, row 0 has " + std::to_string(out.front().size()));
    }
    out.push_back(std::move(values));
  }
  RecordSI(key, out);
  return out;
}

std::vector<std::string> Table::Strings(std::string_view key,
                                        const std::vector<std::string>& allowed,
                                        std::size_t min_count, std::size_t max_count) const {
  if (Recording()) {
    Report(key, Request(KeyRequest::Type::kStrings, "",
                        Joined(allowed.empty() ? "" : "each one of " + JoinQuoted(allowed),
                               Count(min_count, max_count))));
  }
  const auto* n = static_cast<const toml::node*>(Find(key));
  if (!n) Fail(key, "required key is missing (an array of strings)");
  const auto* arr = n->as_array();
  if (!arr) Fail(key, "expected an array of strings, found " + TypeName(*n));
  if (arr->size() < min_count || arr->size() > max_count) {
    Fail(key, "has " + std::to_string(arr->size()) + " entries: allowed " +
                  std::to_string(min_count) + " to " + std::to_string(max_count));
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto& e = *arr->get(i);
    if (!e.is_string())
      Fail(key, "entry " + std::to_string(i) + " is " + TypeName(e) + ", expected a string");
    const std::string v = e.as_string()->get();
    if (v.find('\0') != std::string::npos) {
      Fail(key, "entry " + std::to_string(i) + " \"" + EchoValue(v) +
                    "\" holds a NUL character (\\u0000)");
    }
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      Fail(key, "entry " + std::to_string(i) + " \"" + EchoValue(v) + "\" is not allowed: one of " +
                    JoinQuoted(allowed));
    }
    out.push_back(v);
  }
  RecordSI(key, out);
  return out;
}

Table Table::Subtable(std::string_view key) const {
  if (Recording()) Report(key, Request(KeyRequest::Type::kTable, "", ""));
  const QuietReads quiet(state_);
  auto t = OptionalSubtable(key);
  if (!t) Fail(key, "required table [" + KeyPath(key) + "] is missing");
  return *t;
}

std::optional<Table> Table::OptionalSubtable(std::string_view key) const {
  if (Recording()) {
    KeyRequest r = Request(KeyRequest::Type::kTable, "", "");
    r.optional_table = true;
    Report(key, r);
  }
  const auto* n = static_cast<const toml::node*>(Find(key));
  if (!n) return std::nullopt;
  if (!n->is_table()) Fail(key, "expected a table, found " + TypeName(*n) + " " + Render(*n));
  return Table(state_, n->as_table(), KeyPath(key), Location(key));
}

std::vector<Table> Table::TableArray(std::string_view key, std::size_t min_count,
                                     std::size_t max_count) const {
  if (Recording()) {
    KeyRequest r = Request(KeyRequest::Type::kTableArray, "",
                           min_count == 0 ? Count(1, max_count) : Count(min_count, max_count));
    r.optional_table = min_count == 0;
    Report(key, r);
  }
  const auto* n = static_cast<const toml::node*>(Find(key));
  std::vector<Table> out;
  if (!n) {
    if (min_count > 0) Fail(key, "required array of tables [[" + KeyPath(key) + "]] is missing");
    return out;
  }
  const auto* arr = n->as_array();
  if (!arr || !arr->is_array_of_tables()) {
    Fail(key, "expected an array of tables ([[" + KeyPath(key) + "]]), found " + TypeName(*n));
  }
  if (arr->size() < min_count || arr->size() > max_count) {
    Fail(key, "has " + std::to_string(arr->size()) + " entries: allowed " +
                  std::to_string(min_count) + " to " + std::to_string(max_count));
  }
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto& elem = *arr->get(i)->as_table();
    SourceLocation where = LocationOf(elem.source(), state_->main_file);
    if (where.line <= 0) where = Location(key);
    out.push_back(Table(state_, &elem, KeyPath(key) + "[" + std::to_string(i) + "]", where));
  }
  return out;
}

// ---------------------------------------------------------------- StudyInput

StudyInput::StudyInput(std::unique_ptr<internal::InputState> state) : state_(std::move(state)) {}
StudyInput::StudyInput(StudyInput&&) noexcept = default;
StudyInput& StudyInput::operator=(StudyInput&&) noexcept = default;
StudyInput::~StudyInput() = default;

StudyInput StudyInput::Load(const std::string& path) {
  if (path.find('\0') != std::string::npos) {
    throw StudyFileError(SourceLocation{EchoValue(path), 0, 0}, "",
                         "the study file name holds a NUL character");
  }
  auto state = std::make_unique<internal::InputState>();
  state->main_file = path;
  std::vector<std::string> stack;
  state->doc = state->LoadRecursive(path, stack, SourceLocation{path, 0, 0});
  return StudyInput(std::move(state));
}

StudyInput StudyInput::Parse(std::string_view text, const std::string& virtual_path) {
  auto state = std::make_unique<internal::InputState>();
  state->main_file = virtual_path;
  std::vector<std::string> stack{fs::weakly_canonical(virtual_path).string()};
  state->doc = state->FromText(text, virtual_path, stack);
  return StudyInput(std::move(state));
}

StudyInput StudyInput::LoadEmbedded(const std::string& path) {
  auto state = std::make_unique<internal::InputState>();
  state->main_file = path;
  state->embedded = true;
  std::vector<std::string> stack;
  state->doc = state->LoadRecursive(path, stack, SourceLocation{path, 0, 0});
  return StudyInput(std::move(state));
}

void StudyInput::AttachRecorder(KeyRecorder* recorder) { state_->recorder = recorder; }

Table StudyInput::Root() const {
  // The top-level table has no header line of its own: a key missing from it names line 1.
  return Table(state_.get(), &state_->doc, "", SourceLocation{state_->main_file, 1, 1});
}

namespace {
void CheckTable(const toml::table& t, const std::string& path, const internal::InputState& st) {
  const auto it = st.asked.find(&t);
  for (auto&& [k, v] : t) {
    const std::string key(k.str());
    const std::string key_path = path.empty() ? EchoValue(key) : path + "." + EchoValue(key);
    const bool known = it != st.asked.end() && it->second.count(key) > 0;
    if (!known) {
      std::string message = "unknown key";
      if (it != st.asked.end()) {
        std::string best;
        std::size_t best_d = 1000;
        for (const auto& cand : it->second) {
          const std::size_t d = EditDistance(key, cand);
          if (d < best_d) best_d = d, best = cand;
        }
        if (!best.empty() && best_d <= std::max<std::size_t>(3, key.size() / 3)) {
          message += " (did you mean \"" + best + "\"?)";
        }
        std::string all;
        for (const auto& cand : it->second) all += (all.empty() ? "" : ", ") + cand;
        message += "; known keys here: " + all;
      } else {
        message += ": this table is not used by the study kind";
      }
      throw StudyFileError(LocationOf(k.source(), st.main_file), key_path, message);
    }
    if (auto* sub = v.as_table()) {
      CheckTable(*sub, key_path, st);
    } else if (auto* arr = v.as_array(); arr && arr->is_array_of_tables()) {
      for (std::size_t i = 0; i < arr->size(); ++i) {
        CheckTable(*arr->get(i)->as_table(), key_path + "[" + std::to_string(i) + "]", st);
      }
    }
  }
}
}  // namespace

void StudyInput::CheckAllKnown() const { CheckTable(state_->doc, "", *state_); }

namespace {
void CollectUnread(const toml::table& t, const std::string& path, const internal::InputState& st,
                   std::vector<std::string>& out) {
  const auto it = st.read.find(&t);
  for (auto&& [k, v] : t) {
    const std::string key(k.str());
    const std::string key_path = path.empty() ? EchoValue(key) : path + "." + EchoValue(key);
    if (it == st.read.end() || it->second.count(key) == 0) {
      out.push_back(LocationOf(k.source(), st.main_file).ToString() + ": " + key_path);
      continue;  // what lies below an unread key is unread too: report the key once
    }
    if (auto* sub = v.as_table()) {
      CollectUnread(*sub, key_path, st, out);
    } else if (auto* arr = v.as_array(); arr && arr->is_array_of_tables()) {
      for (std::size_t i = 0; i < arr->size(); ++i) {
        CollectUnread(*arr->get(i)->as_table(), key_path + "[" + std::to_string(i) + "]", st, out);
      }
    }
  }
}
}  // namespace

std::vector<std::string> StudyInput::UnreadKeys() const {
  std::vector<std::string> out;
  CollectUnread(state_->doc, "", *state_, out);
  return out;
}

nlohmann::json StudyInput::AsGiven() const {
  std::ostringstream os;
  os << toml::json_formatter{state_->doc};
  return nlohmann::json::parse(os.str());
}

nlohmann::json StudyInput::AsSI() const { return state_->si; }

std::vector<std::string> StudyInput::Files() const { return state_->files; }

std::vector<std::string> StudyInput::IncludeNotes() const { return state_->include_notes; }

std::string StudyInput::Hash() const {
  const std::string text = AsGiven().dump();
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace design::study
