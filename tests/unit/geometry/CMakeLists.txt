add_executable(test_geometry
  test_carm_projection.cpp
  test_carm_sweep.cpp
  test_carm_pose.cpp
  test_calibration.cpp
  test_calibration_json.cpp
  test_camera.cpp
)
target_link_libraries(test_geometry PRIVATE af_test_main af_geometry)
target_compile_definitions(test_geometry PRIVATE
  AF_GEOMETRY_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  AF_ASSETS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../../assets")
af_add_catch_test(geometry test_geometry)
# The largest single allocation, for the refused calibration files (tests/unit/io/alloc_probe.h).
target_sources(test_geometry PRIVATE ../io/alloc_probe.cpp)
