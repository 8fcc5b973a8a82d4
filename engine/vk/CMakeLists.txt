add_library(af_vk STATIC
  vk_check.cpp
  context.cpp
  buffer.cpp
  image.cpp
  commands.cpp
  descriptors.cpp
  descriptor_pool.cpp
  pipeline_object.cpp
  kernel.cpp
  frame_context.cpp
  render_pass.cpp
  graphics_pipeline.cpp
  volume_texture.cpp
  swapchain.cpp
)
target_include_directories(af_vk PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(af_vk PUBLIC af_core Vulkan::Vulkan)
