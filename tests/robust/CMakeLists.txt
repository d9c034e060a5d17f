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
design_test(robust_coil_drive SOURCES coil_drive_test.cc DEPS design::study design::robust)
design_test(robust_config1_region_long SOURCES config1_region_long_test.cc DEPS design::study design::robust LABELS long)
design_test(robust_avc_study SOURCES avc_study_test.cc
  DEPS design::study design::robust nlohmann_json::nlohmann_json)
design_test(robust_damping_floor SOURCES damping_floor_test.cc DEPS design::study design::robust)
design_test(robust_static_alignment SOURCES static_alignment_test.cc DEPS design::robust)
# The sampled PID + MHAVC loop in the time domain, and its estimator and identification.
design_test(robust_avc_simulation SOURCES avc_simulation_test.cc DEPS design::study design::robust)
design_test(robust_harmonic_estimation SOURCES harmonic_estimation_test.cc DEPS design::robust)
design_test(robust_avc_simulation_study SOURCES avc_simulation_study_test.cc
  DEPS design::study design::robust nlohmann_json::nlohmann_json)
design_test(robust_dominant_subspace_config1 SOURCES dominant_subspace_config1_test.cc DEPS design::study design::robust)
design_test(robust_dominant_subspace_full_model_long SOURCES dominant_subspace_full_model_long_test.cc DEPS design::study design::robust LABELS long)
