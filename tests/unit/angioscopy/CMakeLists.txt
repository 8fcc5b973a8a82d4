add_executable(test_angioscopy
  test_picking.cpp
  test_camera_physics.cpp
  test_stereo.cpp
  test_zoom_controller.cpp
  test_fly_through.cpp
)
target_include_directories(test_angioscopy PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_angioscopy PRIVATE af_test_main af_angioscopy af_warnings)
af_add_catch_test(angioscopy test_angioscopy)
