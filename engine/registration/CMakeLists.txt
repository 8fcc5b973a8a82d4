# Rigid MI registration: joint-histogram compute shader + CPU reference, Powell/Brent, pyramid.
add_library(af_registration STATIC
  joint_histogram.cpp
  sample_lattice.cpp
  cpu_metric.cpp
  fast_cpu_metric.cpp
  gpu_metric.cpp
  pyramid.cpp
  rigid_parameters.cpp
  powell.cpp
  quadratic_polish.cpp
  foreground_mask.cpp
  level_metric.cpp
  global_search.cpp
  verdict.cpp
  registration.cpp
  target_error.cpp
)
af_add_shaders(af_registration registration joint_histogram.comp)
target_include_directories(af_registration PUBLIC ${PROJECT_SOURCE_DIR}/engine ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(af_registration PUBLIC af_core af_vk PRIVATE af_warnings)
