add_library(af_core STATIC
  result.cpp
  math.cpp
  volume.cpp
  sampling.cpp
  log.cpp
  parallel_projection.cpp
  perspective_projection.cpp
  fluoro_reference.cpp
  slab_reference.cpp
  mesh.cpp
  mesh_topology.cpp
  image_resample.cpp
  read_faults.cpp
  input_range.cpp
)
target_include_directories(af_core PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(af_core PUBLIC glm::glm af_warnings Threads::Threads)
