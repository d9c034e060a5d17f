#include "design/study/study_kind.h"

#include <stdexcept>

namespace design::study {

void StudyRegistry::Add(std::unique_ptr<StudyKind> kind) {
  if (Find(kind->name()))
    throw std::invalid_argument("study kind registered twice: " + kind->name());
  kinds_.push_back(std::move(kind));
}

const StudyKind* StudyRegistry::Find(const std::string& name) const {
  for (const auto& k : kinds_) {
    if (k->name() == name) return k.get();
  }
  return nullptr;
}

std::vector<const StudyKind*> StudyRegistry::kinds() const {
  std::vector<const StudyKind*> v;
  for (const auto& k : kinds_) v.push_back(k.get());
  return v;
}

std::vector<std::string> StudyRegistry::names() const {
  std::vector<std::string> v;
  for (const auto& k : kinds_) v.push_back(k->name());
  return v;
}

}  // namespace design::study
