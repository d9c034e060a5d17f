# Robust stability studies. two_segment_driveline: the non-dimensional Ch. 3 driveline (modal
# model + exact NCV terms + Floquet stability). amb_sites: AMBs on a driveline FE model.
# harmonic_response: the forced periodic closed loop by harmonic balance and the MHAVC on it.
# coil_drive: coil voltage, slew rate and amplifier power of a steady control current.
# avc_simulation: the sampled MHAVC loop in the time domain (estimator, saturation, contact).
design_library(robust INCLUDE_DIR ${DESIGN_INCLUDE_DIR}
  SOURCES two_segment_driveline.cc amb_sites.cc ncv_amb_driveline.cc robust_stability.cc
          amb_imbalance.cc harmonic_response.cc coil_drive.cc avc_box.cc static_alignment.cc
          harmonic_estimation.cc avc_simulation.cc avc_simulation_case.cc
  PUBLIC_DEPS design_core design_coupling design_floquet design_harmonic design_model
              design_control design_analysis design_section design_parallel Eigen3::Eigen)
