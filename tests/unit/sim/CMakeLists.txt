add_executable(test_sim
  test_anatomy.cpp
  test_vessel_tree.cpp
  test_phantom_options.cpp
  test_phantom_determinism.cpp
  test_phantom_angio.cpp
  test_phantom_ct_mr.cpp
  test_phantom_timing.cpp
)
target_link_libraries(test_sim PRIVATE af_test_main af_sim)
af_add_catch_test(sim test_sim)
