# Simulated fluoroscopy: DRR of a volume through the C-arm geometry of every frame, a guidewire
# advancing along a phantom vessel, quantum noise and the display transform, served as an
# af::FrameSource. Depends on sim (vessel centrelines), render (GPU DRR), geometry, io.
add_library(af_fluoro STATIC
  guidewire_path.cpp
  guidewire_projection.cpp
  quantum_noise.cpp
  fluoro_simulator.cpp
)
target_include_directories(af_fluoro PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(af_fluoro PUBLIC af_sim af_render af_geometry af_io PRIVATE af_warnings)

