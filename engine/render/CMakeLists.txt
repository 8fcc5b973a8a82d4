add_library(af_render STATIC
  image_kernel.cpp
  projection_renderer.cpp
  drr_renderer.cpp
)
af_add_shaders(af_render render project.comp drr.comp)
target_include_directories(af_render PUBLIC ${PROJECT_SOURCE_DIR}/engine ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(af_render PUBLIC af_core af_vk)
