add_executable(test_gpu_motion
  ../gpu_main.cpp
  ../gpu_fixture.cpp
  test_motion_check.cpp
)
target_include_directories(test_gpu_motion PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(test_gpu_motion PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(test_gpu_motion PRIVATE Catch2::Catch2 af_test_main af_session af_motion af_fluoro af_sim af_vk)
af_add_catch_test(gpu_motion test_gpu_motion)
