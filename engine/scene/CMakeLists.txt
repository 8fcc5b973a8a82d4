# What is shown: layers, C-arm state, slab, transfer functions, blend settings; JSON; change
# tracking.
add_library(af_scene STATIC
  scene_json.cpp
  scene_loader.cpp
)
target_include_directories(af_scene PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(af_scene PUBLIC af_render af_geometry af_io af_core nlohmann_json::nlohmann_json PRIVATE af_warnings)
