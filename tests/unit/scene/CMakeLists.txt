add_executable(test_scene test_scene.cpp)
target_link_libraries(test_scene PRIVATE af_test_main af_scene)
target_compile_definitions(test_scene PRIVATE AF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
af_add_catch_test(scene test_scene)
