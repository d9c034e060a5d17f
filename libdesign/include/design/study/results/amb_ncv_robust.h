#pragma once
// The typed result of an `amb_ncv_robust` study (Configuration I, thesis Ch. 4: the nominal
// modal summary of Table 4.6, the design point's robust stability over the operating box, model
// variants, the (k_p, k_d) gain map of Fig. 4.3 and the robust region's boundary) and its
// results.json form, written once.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "design/control/controller_blocks.h"
#include "design/robust/ncv_amb_driveline.h"
#include "design/robust/robust_stability.h"

namespace design::study {

/// The design point over the same box for one model variant (retained modes, sensor offset).
struct AmbNcvVariantResult {
  std::string label{};                     ///< "modes 12", "sensor offset 5.000000 mm"
  int modes{};                             ///< retained modes [-]
  double sensor_offset_m{};                ///< sensor (non-collocation) offset [m]
  double highest_retained_frequency_Hz{};  ///< the highest retained basis mode [Hz]
  double levitation_limit_kp_A_m{};        ///< the variant's levitation limit [A/m]
  /// Verdicts, S (Eq. 4.29), the worst exponent and where, over the box.
  robust::RobustStabilityResult stability{};
  robust::DrivelineOperatingPoint worst_point{};  ///< the box point of the worst exponent
};

/// The robust region of the gain map: the bounding intervals of the S = 1 designs.
struct AmbNcvGainMapRegion {
  std::size_t designs{};         ///< (k_p, k_d) designs mapped [-]
  std::size_t robust_designs{};  ///< of which S = 1 [-]
  /// [lowest, highest] k_p and k_d of the robust designs (meaningful when robust_designs > 0).
  std::pair<double, double> kp_A_m{};
  std::pair<double, double> kd_A_s_m{};
};

/// One k_p row of the traced robust region.
struct AmbNcvRobustRow {
  double kp_A_m{};  ///< k_p of the row [A/m]
  /// The S = 1 intervals along k_d (at most two listed) [A s/m].
  std::vector<std::pair<double, double>> kd_intervals_A_s_m{};
};

/// What an `amb_ncv_robust` study found.
struct AmbNcvRobustStudyResults {
  int fe_dofs{};                                 ///< degrees of freedom of the FE model [-]
  int modes{};                                   ///< retained modes [-]
  double highest_retained_frequency_rad_s{};     ///< highest retained basis mode [rad/s]
  double first_truncated_frequency_rad_s{};      ///< first basis mode not retained [rad/s]
  int closed_loop_states{};                      ///< 2 modes + 6 controller states [-]
  std::vector<robust::NominalMode> table_4_6{};  ///< nominal closed-loop modes (Table 4.6)
  double levitation_limit_kp_A_m{};              ///< the smallest k_p that levitates [A/m]
  control::PidOptions design_pid{};              ///< the design point's gains
  std::size_t design_points{};                   ///< operating points evaluated [-]
  /// The design point's verdicts, S (Eq. 4.29) and worst exponent over the box.
  robust::RobustStabilityResult design_stability{};
  robust::DrivelineOperatingPoint design_worst_point{};         ///< where the worst exponent is
  std::optional<std::vector<AmbNcvVariantResult>> variants{};   ///< with model variants
  std::optional<AmbNcvGainMapRegion> gain_map{};                ///< with a gain map
  std::optional<std::vector<AmbNcvRobustRow>> robust_region{};  ///< with a traced boundary
};

/// {model {fe_dofs, modes, highest_retained_frequency_Hz, first_truncated_frequency_Hz,
/// closed_loop_states}, table_4_6 [{kind, frequency_Hz, damping_ratio}], levitation_limit_kp_A_m,
/// design_point {kp_A_m, kd_A_s_m, ki_A_m_s, points, unstable_points, robust_stability_index_S,
/// worst_exponent_per_s, worst_point}} and, where set, variants [...], gain_map {designs,
/// robust_designs, kp_A_m, kd_A_s_m} and robust_region [{kp_A_m, kd_intervals_A_s_m}].
nlohmann::json ToJson(const AmbNcvRobustStudyResults& r);

}  // namespace design::study
