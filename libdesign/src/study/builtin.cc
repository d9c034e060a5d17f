#include "design/study/kinds.h"
#include "design/study/study_kind.h"

namespace design::study {

StudyRegistry BuiltinStudies() {
  StudyRegistry registry;
  registry.Add(MakeLaminateStudyKind());
  registry.Add(MakeNcvStabilityStudyKind());
  registry.Add(MakeRotordynamicsStudyKind());
  registry.Add(MakeFloquetStudyKind());
  registry.Add(MakeAmbFrequencyResponseStudyKind());
  registry.Add(MakeAmbNcvRobustStudyKind());
  registry.Add(MakePidOptimizationStudyKind());
  registry.Add(MakeDesignOptimizationStudyKind());
  registry.Add(MakeAvcStudyKind());
  registry.Add(MakeAvcSimulationStudyKind());
  registry.Add(MakeHinfStudyKind());
  registry.Add(MakeConfig2HinfStudyKind());
  return registry;
}

}  // namespace design::study
