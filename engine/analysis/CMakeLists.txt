# Vessel analysis: centreline graph, diameters in the normal plane with the blur correction,
# stenoses, aneurysm measures, the report and centrelines files. Depends on core, io (files,
# JSON) and segmentation (the wall field, the parallel helper), not on render.
add_library(af_analysis STATIC
  distance_transform.cpp
  nearest_voxel.cpp
  piece_tracer.cpp
  centreline_rescue.cpp
  centreline.cpp
  thin_vessels.cpp
  blurred_disk.cpp
  cross_section.cpp
  stenosis.cpp
  aneurysm.cpp
  vessel_analysis.cpp
  centreline_json.cpp
  report_json.cpp
)
target_include_directories(af_analysis PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(af_analysis PUBLIC af_segmentation af_io af_core PRIVATE af_warnings)
