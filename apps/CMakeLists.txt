add_executable(angiofuse
  angiofuse/main.cpp
  angiofuse/json_output.cpp
  angiofuse/cmd_info.cpp
  angiofuse/cmd_phantom.cpp
  angiofuse/cmd_carm.cpp
  angiofuse/cmd_demo.cpp
  angiofuse/cmd_render.cpp
  angiofuse/cmd_segment.cpp
  angiofuse/cmd_drr.cpp
  angiofuse/cmd_fluoro.cpp
  angiofuse/cmd_register.cpp
  angiofuse/cmd_vr.cpp
  angiofuse/cmd_mpr.cpp
  angiofuse/cmd_analyze.cpp
  angiofuse/cmd_motion_check.cpp
  angiofuse/view_options.cpp
  angiofuse/endoscope_options.cpp
  angiofuse/cmd_endoscope.cpp
  angiofuse/cmd_pick.cpp
  angiofuse/cmd_fly.cpp
)
target_include_directories(angiofuse PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(angiofuse PRIVATE af_angioscopy af_motion af_session af_registration af_fluoro af_segmentation af_scene af_render af_render_reference af_geometry af_sim af_io af_vk af_core
  CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(angiofuse PRIVATE af_analysis)

# The phantom session shared by the demo, the trace tool and the viewer, and their frame helpers.
# The live session (live_session.h): fused view, live-only fallbacks and background recovery.
add_library(af_session STATIC session/phantom_session.cpp session/frame_helpers.cpp
  session/live_state.cpp session/cpu_fluoro_path.cpp session/status_banner.cpp session/layer_source.cpp
  session/gpu_stack.cpp session/rebuild_worker.cpp session/live_session.cpp session/live_faults.cpp
  session/thread_priority.cpp session/live_report.cpp)
target_include_directories(af_session PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(af_session PUBLIC af_fluoro af_segmentation af_registration af_render af_sim af_io af_vk af_core
  nlohmann_json::nlohmann_json CLI11::CLI11 PRIVATE af_warnings)
# The patient-motion check on a schedule (trace tool, viewer).
target_sources(af_session PRIVATE session/motion_schedule.cpp)
target_link_libraries(af_session PUBLIC af_motion)

add_executable(angiofuse-trace trace/main.cpp trace/trace_report.cpp trace/soak.cpp trace/soak_control.cpp
  trace/live_run.cpp)
target_include_directories(angiofuse-trace PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(angiofuse-trace PRIVATE af_session af_scene af_io af_vk CLI11::CLI11 opencv_core opencv_imgproc
  opencv_imgcodecs af_warnings)

# The interactive viewer: the fused C-arm view, volume rendering, MPR and angioscopy of the
# phantom session or a scene in a GLFW window (engine/platform) with Dear ImGui panels, composed
# on the GPU into the swapchain; --frames N runs N frames and prints a JSON summary.
add_executable(angiofuse-viewer viewer/main.cpp viewer/viewer_loop.cpp viewer/viewer_summary.cpp
  viewer/viewer_session.cpp viewer/fused_source.cpp viewer/volume_views.cpp viewer/angioscopy_view.cpp
  viewer/view_layout.cpp viewer/frame_composer.cpp viewer/view_overlay.cpp viewer/panels.cpp viewer/tf_editor.cpp
  viewer/fused_texture.cpp viewer/live_log.cpp viewer/viewer_faults.cpp viewer/window_device.cpp
  viewer/window_screen.cpp viewer/window_keeper.cpp)
target_include_directories(angiofuse-viewer PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(angiofuse-viewer PRIVATE af_session af_angioscopy af_analysis af_scene af_render af_io af_platform af_vk
  CLI11::CLI11 nlohmann_json::nlohmann_json af_warnings)

# Checks every program applies to every option value (empty, NaN, infinity): apps/cli.
add_library(af_cli STATIC cli/cli_values.cpp)
target_include_directories(af_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(af_cli PUBLIC CLI11::CLI11 af_core PRIVATE af_warnings)
foreach(program angiofuse angiofuse-trace angiofuse-viewer)
  target_link_libraries(${program} PRIVATE af_cli)
endforeach()
