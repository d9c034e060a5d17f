#include "design/study/key_recorder.h"

#include <algorithm>
#include <cctype>

namespace design::study {

namespace {

// "driveline.ambs[2].x" -> "driveline.ambs[].x": the entries of an array of tables share keys.
std::string WithoutIndices(const std::string& path) {
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    out += path[i];
    if (path[i] != '[') continue;
    std::size_t j = i + 1;
    while (j < path.size() && std::isdigit(static_cast<unsigned char>(path[j]))) ++j;
    if (j < path.size() && path[j] == ']' && j > i + 1) i = j - 1;
  }
  return out;
}

const char* TypeWord(KeyRequest::Type type) {
  switch (type) {
    case KeyRequest::Type::kPresence:
      return "";
    case KeyRequest::Type::kNumber:
    case KeyRequest::Type::kQuantity:
      return "number";
    case KeyRequest::Type::kAbsoluteTemperature:
      return "temperature";
    case KeyRequest::Type::kNumbers:
    case KeyRequest::Type::kQuantities:
      return "array of numbers";
    case KeyRequest::Type::kInteger:
      return "integer";
    case KeyRequest::Type::kBoolean:
      return "boolean";
    case KeyRequest::Type::kString:
      return "string";
    case KeyRequest::Type::kChoice:
      return "choice";
    case KeyRequest::Type::kStrings:
      return "array of strings";
    case KeyRequest::Type::kNumberMatrix:
      return "matrix of numbers";
    case KeyRequest::Type::kTable:
      return "table";
    case KeyRequest::Type::kTableArray:
      return "array of tables";
  }
  return "";
}

// Keeps the first value; a different later one means it depends on the file.
void Merge(std::optional<std::string>* kept, const std::string& value, bool* depends_on_file) {
  if (!kept->has_value()) {
    *kept = value;
  } else if (**kept != value) {
    *depends_on_file = true;
  }
}

}  // namespace

void KeyRecorder::StartFile() { ++files_; }

void KeyRecorder::Record(const KeyRequest& request) {
  const auto id = std::make_pair(WithoutIndices(request.table), request.key);
  auto [it, inserted] = heard_.try_emplace(id);
  Heard& h = it->second;
  if (inserted) h.order = heard_.size();
  if (request.present && h.last_file_present != files_) {
    h.last_file_present = files_;
    ++h.files_with_key;
  }
  if (request.type == KeyRequest::Type::kPresence) {
    h.presence_checked = true;
    return;
  }
  if (std::find(h.types.begin(), h.types.end(), request.type) == h.types.end()) {
    h.types.push_back(request.type);
  }
  h.optional_table = h.optional_table || request.optional_table;
  h.required = h.required || (!request.default_value && !request.optional_table);
  Merge(&h.unit, request.unit, &h.depends_on_file);
  Merge(&h.allowed, request.allowed, &h.depends_on_file);
  Merge(&h.default_value, request.default_value.value_or(""), &h.depends_on_file);
}

std::vector<KeyEntry> KeyRecorder::Keys() const {
  std::vector<std::pair<const std::pair<std::string, std::string>*, const Heard*>> all;
  for (const auto& [id, h] : heard_) all.emplace_back(&id, &h);
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    if (a.first->first != b.first->first) return a.first->first < b.first->first;
    return a.second->order < b.second->order;
  });
  std::vector<KeyEntry> out;
  for (const auto& [id, h] : all) {
    KeyEntry e;
    e.table = id->first;
    e.key = id->second;
    // The same word for a number and a quantity (the unit column tells them apart).
    std::vector<std::string> words;
    for (const KeyRequest::Type t : h->types) {
      const std::string w = TypeWord(t);
      if (std::find(words.begin(), words.end(), w) == words.end()) words.push_back(w);
    }
    for (const auto& w : words) e.type += (e.type.empty() ? "" : " or ") + w;
    if (e.type.empty()) e.type = "?";  // only checked for, never read by a file heard
    e.unit = h->unit.value_or("");
    e.allowed = h->allowed.value_or("");
    const std::string given = h->default_value.value_or("");
    if (!given.empty()) {
      e.default_value = given;
    } else if (h->required && !h->presence_checked) {
      e.default_value = "required";
    } else {
      e.default_value = "optional";
    }
    e.depends_on_file = h->depends_on_file;
    e.files_with_key = h->files_with_key;
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace design::study
