# Ch. 3 two-segment driveline: modal model, NCV terms, Floquet maps, and the ncv_stability study.
design_test(robust_two_segment_driveline SOURCES two_segment_driveline_test.cc DEPS design::robust)
design_test(robust_ncv_stability_study SOURCES ncv_stability_study_test.cc
  DEPS design::study nlohmann_json::nlohmann_json)
design_test(robust_ncv_amb_driveline SOURCES ncv_amb_driveline_test.cc DEPS design::study design::robust)
design_test(robust_amb_ncv_robust_study SOURCES amb_ncv_robust_study_test.cc
  DEPS design::study design::robust nlohmann_json::nlohmann_json)
design_test(robust_amb_imbalance SOURCES amb_imbalance_test.cc DEPS design::study design::robust)
design_test(robust_harmonic_response SOURCES harmonic_response_test.cc DEPS design::study design::robust)
design_test(robust_avc_box SOURCES avc_box_test.cc DEPS design::study design::robust)
design_test(robust_config1_region_long SOURCES config1_region_long_test.cc DEPS design::study design::robust LABELS long)
design_test(robust_avc_study SOURCES avc_study_test.cc
  DEPS design::study design::robust nlohmann_json::nlohmann_json)
design_test(robust_damping_floor SOURCES damping_floor_test.cc DEPS design::study design::robust)
design_test(robust_dominant_subspace_config1 SOURCES dominant_subspace_config1_test.cc DEPS design::study design::robust)
design_test(robust_dominant_subspace_full_model_long SOURCES dominant_subspace_full_model_long_test.cc DEPS design::study design::robust LABELS long)
