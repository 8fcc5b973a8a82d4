add_executable(test_segmentation
  test_marching_cubes.cpp
  test_thresholds.cpp
  test_hysteresis.cpp
  test_mesh_postprocess.cpp
  test_vessel_phantom.cpp
  test_half_maximum.cpp
)
target_link_libraries(test_segmentation PRIVATE af_test_main af_segmentation af_sim af_mesh_io af_analysis_phantoms)
target_include_directories(test_segmentation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
af_add_catch_test(segmentation test_segmentation)

# Reads ../shared/data/avm_angio.nii.gz: exits 77 (skipped) when the folder is missing.
add_executable(test_segmentation_data test_avm_angio.cpp)
target_link_libraries(test_segmentation_data PRIVATE af_test_main af_segmentation af_io)
target_include_directories(test_segmentation_data PRIVATE ${PROJECT_SOURCE_DIR}/tests)
af_add_shared_data_test(segmentation_data test_segmentation_data)
