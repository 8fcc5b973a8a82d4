# GPU stress tests: opacity correction in float vs double, Vulkan fault injection through the
# fusion renderer, every GPU path 1e5 mm from the origin. The probe shader lives here, not in shaders/, because it only serves the test.
add_executable(test_gpu_stress
  ../gpu_main.cpp
  ../gpu_fixture.cpp
  ../fusion_scene.cpp
  test_opacity_precision.cpp
  test_fault_injection.cpp
  test_far_from_origin.cpp
  test_live_session.cpp
)
af_add_shaders(test_gpu_stress ../tests/gpu/stress opacity_probe.comp)
target_include_directories(test_gpu_stress PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/gpu
  ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(test_gpu_stress PRIVATE Catch2::Catch2 af_test_main af_session af_render af_registration af_vk af_geometry)
af_add_catch_test(gpu_stress test_gpu_stress)
