#include "design/study/configuration_one.h"

#include <string>

#include "design/parametric/driveline.h"
#include "design/study/amb_input.h"
#include "design/study/input.h"
#include "kinds/ncv_amb_input.h"

namespace design::study {

namespace {

struct ConfigurationOne {
  robust::NcvAmbDrivelineSpec spec;
  control::AxisControllerOptions controller;
};

// The compiled-in files read exactly as a study that includes them is read, except that the
// AMBs stay sites of the spec (the reduced-model builder adds their rotors and sensor planes to
// the structure, robust::AddAmbsToSpec) instead of being added to the structure here.
ConfigurationOne ReadConfigurationOne() {
  const StudyInput input = StudyInput::LoadEmbedded(std::string(kConfigurationOneFile));
  const Table root = input.Root();
  const AmbDrivelineInput a = ReadAmbDriveline(root.Subtable("driveline"));
  ConfigurationOne c;
  c.spec.rotor = parametric::StructureAt(a.driveline.baseline, 0.0, false);
  c.spec.build = a.driveline.build;
  c.spec.ambs = a.ambs;
  ReadNcvChain(root.Subtable("ncv"), a.driveline, true, &c.spec);
  c.controller = a.controller;
  input.CheckAllKnown();
  return c;
}

}  // namespace

robust::NcvAmbDrivelineSpec ConfigurationOneSpec() { return ReadConfigurationOne().spec; }

control::AxisControllerOptions ConfigurationOneController() {
  return ReadConfigurationOne().controller;
}

}  // namespace design::study
