add_executable(test_registration
  test_joint_histogram.cpp
  test_powell.cpp
  test_quadratic_polish.cpp
  test_pyramid.cpp
  test_cpu_metric.cpp
  test_registration_cpu.cpp
  test_foreground_mask.cpp
  test_verdict.cpp
)
target_link_libraries(test_registration PRIVATE af_test_main af_registration af_sim af_warnings)
af_add_catch_test(registration test_registration)
