add_executable(test_gpu_registration
  ../gpu_main.cpp
  ../gpu_fixture.cpp
  test_gpu_metric.cpp
  test_gpu_registration.cpp
  test_gpu_registration_stroke.cpp
  test_gpu_registration_trust.cpp
)
target_include_directories(test_gpu_registration PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(test_gpu_registration PRIVATE Catch2::Catch2 af_test_main af_registration af_sim af_io af_warnings)
af_add_catch_test(gpu_registration test_gpu_registration "~[shared_data]")
af_add_shared_data_test(gpu_registration_shared_data test_gpu_registration "[shared_data]")
