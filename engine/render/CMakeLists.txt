add_library(af_render STATIC
  image_kernel.cpp
  loop_limit.cpp
  projection_renderer.cpp
  drr_renderer.cpp
  drr_geometry.cpp
  transfer_function.cpp
  transfer_widgets.cpp
  table_texture.cpp
  preintegration.cpp
  slab_slices.cpp
  fusion_resources.cpp
  fusion_renderer.cpp
  fusion_frame.cpp
  volume/render_settings.cpp
  volume/ray_lattice.cpp
  volume/render_target.cpp
  volume/transfer_tables.cpp
  volume/empty_space_grid.cpp
  volume/volume_renderer.cpp
  volume/volume_slicer.cpp
  volume/tf_presets.cpp
  volume/mpr.cpp
  volume/target_ops.cpp
  volume/render_spec.cpp
)
af_add_shaders(af_render render
  project.comp drr.comp
  mesh.vert mesh.frag slice.vert slice.frag fullscreen.vert fluoro_blend.frag)
af_add_shaders(af_render volume
  raycast.comp block_range.comp block_gradient.comp surface_bound.comp brick_range.comp brick_visibility.comp brick_distance.comp preintegrate.comp preclassify.comp
  slice_volume.vert slice_volume.frag upscale.comp)
target_include_directories(af_render PUBLIC ${PROJECT_SOURCE_DIR}/engine ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(af_render PUBLIC af_core af_vk af_geometry af_segmentation nlohmann_json::nlohmann_json)
af_embed_tf_presets(af_render)
add_subdirectory(reference)
