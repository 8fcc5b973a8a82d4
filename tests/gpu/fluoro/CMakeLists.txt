add_executable(test_gpu_fluoro
  ../gpu_main.cpp
  ../gpu_fixture.cpp
  test_drr_carm.cpp
  test_drr_beads.cpp
  test_fluoro_simulator.cpp
)
target_include_directories(test_gpu_fluoro PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(test_gpu_fluoro PRIVATE Catch2::Catch2 af_test_main af_fluoro af_vk)
target_compile_definitions(test_gpu_fluoro PRIVATE AF_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
af_add_catch_test(gpu_fluoro test_gpu_fluoro)
