# Numerical stress tests (CPU): C-arm geometry at the poles and extreme distances, MI on
# degenerate histograms, far-from-origin coordinates, self-registration from random starts.
add_executable(test_stress
  test_stress_carm.cpp
  test_stress_metric.cpp
  test_stress_registration.cpp
)
target_link_libraries(test_stress PRIVATE af_test_main af_geometry af_registration af_sim af_warnings)
af_add_catch_test(stress test_stress)
