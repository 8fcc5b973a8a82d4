add_executable(test_gpu
  gpu_main.cpp
  gpu_fixture.cpp
  test_vk_context.cpp
  test_projection.cpp
  test_drr.cpp
  fusion_scene.cpp
  test_fusion.cpp
)
target_include_directories(test_gpu PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(test_gpu PRIVATE Catch2::Catch2 af_test_main af_render af_vk af_geometry)
af_add_catch_test(gpu test_gpu)
add_subdirectory(fluoro)
add_subdirectory(registration)
add_subdirectory(stress)
add_subdirectory(volume)
add_subdirectory(motion)
