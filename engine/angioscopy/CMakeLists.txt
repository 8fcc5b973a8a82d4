# Virtual angioscopy (seed 002) on the volume renderer's core: the classified volume on the CPU
# (picking, rulers, camera physics), stereo pairs, and the interactive endoscopic view (zoom
# rendering, the high-quality region). Depends on render, geometry and core only.
add_library(af_angioscopy STATIC
  opacity_field.cpp
  picking.cpp
  ruler.cpp
  camera_physics.cpp
  stereo.cpp
  angioscopy_preset.cpp
  interactive_view.cpp
  fly_through.cpp
)
target_include_directories(af_angioscopy PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(af_angioscopy PUBLIC af_render af_render_reference af_geometry af_core)
