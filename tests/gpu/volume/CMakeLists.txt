# The volume renderer on the GPU: against itself (skipping, termination, tiles) and against the
# double-precision CPU reference (render/reference), under the validation layer.
add_executable(test_gpu_volume
  ../gpu_main.cpp
  ../gpu_fixture.cpp
  volume_test_data.cpp
  test_raycaster_consistency.cpp
  test_raycaster_vs_reference.cpp
  test_iso_search.cpp
  test_mpr.cpp
  test_adaptive_sampling.cpp
  test_interactive_view.cpp
)
target_include_directories(test_gpu_volume PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(test_gpu_volume PRIVATE Catch2::Catch2 af_test_main af_render af_render_reference af_angioscopy af_vk af_geometry)
af_add_catch_test(gpu_volume test_gpu_volume)
