#include "design/control/axis_controller.h"

#include <vector>

#include "design/core/error.h"

namespace design::control {

bool AxisControllerOptions::IsValid(std::string* error) const {
  std::string inner;
  auto fail = [&](const char* element) {
    if (error != nullptr) *error = std::string(element) + "." + inner;
    return false;
  };
  if (!pid.IsValid(&inner)) return fail("pid");
  if (delay && !delay->IsValid(&inner)) return fail("delay");
  if (low_pass && !low_pass->IsValid(&inner)) return fail("low_pass");
  if (lead_lag && !lead_lag->IsValid(&inner)) return fail("lead_lag");
  if (amplifier && !amplifier->IsValid(&inner)) return fail("amplifier");
  return true;
}

AxisController MakeAxisController(const AxisControllerOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "AxisControllerOptions: " + error);
  std::vector<SisoBlock> chain;
  if (options.delay) chain.push_back(PadeDelayBlock(*options.delay));
  if (options.low_pass) chain.push_back(SecondOrderLowPassBlock(*options.low_pass));
  if (options.lead_lag) chain.push_back(LeadLagBlock(*options.lead_lag));
  chain.push_back(PidBlock(options.pid));
  AxisController axis;
  axis.controller = SeriesChain(chain);
  axis.amplifier = options.amplifier ? FirstOrderLowPassBlock(*options.amplifier) : StaticGain(1.0);
  return axis;
}

}  // namespace design::control
