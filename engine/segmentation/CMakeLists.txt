# Vessel segmentation: automatic thresholds, hysteresis with connectivity, marching cubes,
# mesh smoothing and decimation. Depends on core only.
add_library(af_segmentation STATIC
  histogram.cpp
  thresholds.cpp
  half_maximum.cpp
  connected_components.cpp
  hysteresis.cpp
  mc_case_table.cpp
  marching_cubes.cpp
  mesh_smoothing.cpp
  mesh_decimation.cpp
  vessel_pipeline.cpp
)
# engine/core/mesh.cpp and mesh_topology.cpp are compiled into af_core.
target_include_directories(af_segmentation PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(af_segmentation PUBLIC af_core PRIVATE af_warnings)
# The marching cubes rank vertices with popcounts; without this GCC calls libgcc's software
# popcount (measured 11% of the mesh step). Every x86-64 CPU since 2008 has POPCNT.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_options(af_segmentation PRIVATE -mpopcnt)
endif()

