add_executable(test_core
  test_volume.cpp
  test_math.cpp
  test_sampling.cpp
)
target_link_libraries(test_core PRIVATE af_test_main af_core)
af_add_catch_test(core test_core)
