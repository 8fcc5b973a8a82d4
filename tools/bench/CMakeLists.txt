# Benchmarks (not tests): each prints one JSON object with its timings.
add_executable(bench_carm bench_carm.cpp)
target_link_libraries(bench_carm PRIVATE af_geometry af_warnings)

# GPU MIP and DRR against their CPU references (run time against error).
add_executable(bench_projection bench_projection.cpp)
target_link_libraries(bench_projection PRIVATE af_render af_sim af_vk af_core nlohmann_json::nlohmann_json)

add_executable(bench_segmentation bench_segmentation.cpp)
target_link_libraries(bench_segmentation PRIVATE af_segmentation af_sim af_io af_core nlohmann_json::nlohmann_json)
target_include_directories(bench_segmentation PRIVATE ${PROJECT_SOURCE_DIR}/engine)

# Rigid MI registration of the seed-size phantom pair: evaluation rate, time against error,
# capture range (tools/bench/elastix_rigid.sh runs elastix on the same pair).
add_executable(bench_registration bench_registration.cpp)
target_link_libraries(bench_registration PRIVATE af_registration af_sim af_io af_vk af_core nlohmann_json::nlohmann_json)

# GPU DRR through the C-arm: CT phantom vs the CPU reference, analytic spheres vs closed form;
# tools/bench/plastimatch_drr.sh runs plastimatch on the same analytic phantom.
add_executable(bench_drr bench_drr.cpp)
target_link_libraries(bench_drr PRIVATE af_render af_geometry af_sim af_io af_vk af_core nlohmann_json::nlohmann_json af_warnings)

# The soak's control workload: how often this machine alone stretches a frame past 3x its median.
add_executable(bench_soak_control soak_control.cpp)
target_include_directories(bench_soak_control PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_soak_control PRIVATE af_core CLI11::CLI11 nlohmann_json::nlohmann_json af_warnings)

# The volume renderer's run time against error for every method and setting, scored against the
# CPU reference in double; tools/bench/vtk_volume_render.py measures VTK on the same view.
add_executable(bench_volume_render bench_volume_render.cpp)
target_include_directories(bench_volume_render PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_volume_render PRIVATE af_render_reference af_render af_segmentation af_io af_vk af_core
  CLI11::CLI11 nlohmann_json::nlohmann_json af_warnings)

# Virtual angioscopy inside a vessel: the still frame, zoom rendering and its controller, run
# time against error against the CPU reference from the same eye (VTK beside it:
# tools/bench/vtk_volume_render.py --eye ... --center ...).
add_executable(bench_angioscopy bench_angioscopy.cpp)
target_include_directories(bench_angioscopy PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_angioscopy PRIVATE af_angioscopy af_render_reference af_render af_io af_vk af_core
  CLI11::CLI11 nlohmann_json::nlohmann_json af_warnings)

# Vessel analysis of avm_angio step by step and the diameter error on the test phantoms, which
# it writes for tools/bench/skimage_vessels.py (the scikit-image peer). The phantoms live with
# the tests (tests/unit/analysis), so this needs them built.
if(AF_BUILD_TESTS)
  add_executable(bench_analysis bench_analysis.cpp)
  target_link_libraries(bench_analysis PRIVATE af_analysis af_analysis_phantoms af_io af_core nlohmann_json::nlohmann_json)
  target_include_directories(bench_analysis PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/engine)
endif()

# Issue 15: vessel-only volumes against a whole-head MR from many starts: correct rate and
# whether every incorrect result is flagged (tools/bench/elastix_trust.sh: elastix, same starts).
add_executable(bench_trust bench_trust.cpp)
target_link_libraries(bench_trust PRIVATE af_registration af_sim af_io af_vk af_core nlohmann_json::nlohmann_json)

# The patient-motion check and its 2-D/3-D correction on simulated moved-phantom fluoroscopy.
add_executable(bench_motion bench_motion.cpp)
target_link_libraries(bench_motion PRIVATE af_motion af_fluoro af_sim af_io af_vk af_core nlohmann_json::nlohmann_json af_warnings)
