#include "design/study/study_kind.h"

namespace design::study {

StudyRegistry BuiltinStudies() {
  StudyRegistry registry;
  return registry;
}

}  // namespace design::study
