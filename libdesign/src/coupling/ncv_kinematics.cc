#include "design/coupling/ncv_kinematics.h"

#include <cmath>
#include <sstream>

#include "design/core/error.h"
#include "design/core/units.h"

namespace design::coupling {

bool NcvChain::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (joints.empty()) return fail("NcvChain.joints: at least one joint is required");
  constexpr double kMaxBend = 80.0 * units::kDegToRad;
  for (std::size_t p = 0; p < joints.size(); ++p) {
    const NcvJoint& j = joints[p];
    std::ostringstream field;
    field << "NcvChain.joints[" << p << "]";
    if (!std::isfinite(j.misalignment_v_rad) || !std::isfinite(j.misalignment_w_rad)) {
      return fail(field.str() + ".misalignment_v_rad/_w_rad: must be finite");
    }
    if (!std::isfinite(j.phase_rad)) return fail(field.str() + ".phase_rad: must be finite");
    if (std::hypot(j.misalignment_v_rad, j.misalignment_w_rad) >= kMaxBend) {
      return fail(field.str() + ".misalignment_v_rad/_w_rad: total bend must be below 80 degrees");
    }
  }
  return true;
}

void SetMisalignmentFromInfluenceCoefficients(double overall_v_rad, double overall_w_rad,
                                              const std::vector<double>& c_v,
                                              const std::vector<double>& c_w, NcvChain* chain) {
  DESIGN_THROW_UNLESS(chain != nullptr, "SetMisalignmentFromInfluenceCoefficients: chain is null");
  DESIGN_THROW_UNLESS(c_v.size() == chain->joints.size() && c_w.size() == chain->joints.size(),
                      "SetMisalignmentFromInfluenceCoefficients: c_v and c_w need one "
                      "coefficient per joint");
  for (std::size_t p = 0; p < chain->joints.size(); ++p) {
    chain->joints[p].misalignment_v_rad = c_v[p] * overall_v_rad;
    chain->joints[p].misalignment_w_rad = c_w[p] * overall_w_rad;
  }
}

std::vector<Mat3<double>> StaticShaftFrames(const NcvChain& chain) {
  std::vector<Mat3<double>> frames;
  frames.reserve(chain.joints.size() + 1);
  frames.push_back(Mat3<double>::Identity());
  for (const NcvJoint& j : chain.joints) {
    frames.push_back(frames.back() * Tilt(j.misalignment_v_rad, j.misalignment_w_rad));
  }
  return frames;
}

}  // namespace design::coupling
