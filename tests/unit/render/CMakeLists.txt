add_executable(test_render_reference
  test_reference_sampling.cpp
  test_reference_dvr.cpp
  test_reference_scalar.cpp
  test_reference_iso.cpp
  test_reference_render.cpp
  test_ray_lattice.cpp
  test_transfer_widgets.cpp
  test_preset_defaults.cpp
  test_loop_limit.cpp
  bench_reference.cpp
)
target_link_libraries(test_render_reference PRIVATE af_test_main af_render_reference af_warnings)
af_add_catch_test(render test_render_reference)
