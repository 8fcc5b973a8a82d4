add_executable(test_fluoro
  test_frame_files.cpp
  test_quantum_noise.cpp
  test_guidewire.cpp
  test_drr_geometry.cpp
)
target_link_libraries(test_fluoro PRIVATE af_test_main af_fluoro af_sim opencv_core opencv_imgcodecs af_warnings)
af_add_catch_test(fluoro test_fluoro)
target_compile_definitions(test_fluoro PRIVATE AF_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
