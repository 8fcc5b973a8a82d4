# Closed-form phantoms (tubes, spheres, a Gaussian point spread and noise), shared by the
# segmentation and analysis tests and by tools/bench/bench_analysis.
add_library(af_analysis_phantoms STATIC tube_phantom.cpp)
target_include_directories(af_analysis_phantoms PUBLIC ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(af_analysis_phantoms PUBLIC af_core PRIVATE af_warnings)

add_executable(test_analysis
  test_diameters.cpp
  test_centrelines.cpp
  test_stenosis_aneurysm.cpp
  test_centreline_json.cpp
  test_thin_vessels.cpp
  test_nearest_voxel.cpp
)
target_link_libraries(test_analysis PRIVATE af_test_main af_analysis af_analysis_phantoms af_sim)
target_include_directories(test_analysis PRIVATE ${PROJECT_SOURCE_DIR}/tests)
af_add_catch_test(analysis test_analysis)

# Reads ../shared/data/avm_angio.nii.gz: exits 77 (skipped) when the folder is missing.
add_executable(test_analysis_data test_avm_analysis.cpp)
target_link_libraries(test_analysis_data PRIVATE af_test_main af_analysis af_io)
target_include_directories(test_analysis_data PRIVATE ${PROJECT_SOURCE_DIR}/tests)
af_add_shared_data_test(analysis_data test_analysis_data)
