# Calibration to a measured rock (Section 4): datasets, the strength objective (Eq. 9) over computed
# failure envelopes, the evaluation history.
add_library(calibration
  src/dataset.cpp
  src/deformability.cpp
  src/curve_residual.cpp
  src/effect_candidates.cpp
  src/envelope.cpp
  src/loop_report.cpp
  src/measured_loop.cpp
  src/model_scatter.cpp
  src/modulus_evidence.cpp
  src/gp_optimizer.cpp
  src/history.cpp
  src/job_pool.cpp
  src/parameter_set.cpp
  src/report.cpp
  src/strength_calibration.cpp
  src/synthetic_dataset.cpp
)
target_include_directories(calibration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(calibration PUBLIC dem_io verification PRIVATE NLopt::nlopt)
