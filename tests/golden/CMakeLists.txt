add_executable(test_golden cli_runner.cpp test_cli.cpp test_cli_volume.cpp test_cli_angioscopy.cpp
  test_cli_analyze.cpp test_cli_trust.cpp test_cli_motion.cpp)
target_include_directories(test_golden PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(test_golden PRIVATE af_test_main af_io nlohmann_json::nlohmann_json)
target_compile_definitions(test_golden PRIVATE AF_CLI_PATH="$<TARGET_FILE:angiofuse>"
  AF_TRACE_PATH="$<TARGET_FILE:angiofuse-trace>" AF_VIEWER_PATH="$<TARGET_FILE:angiofuse-viewer>")
add_dependencies(test_golden angiofuse angiofuse-trace angiofuse-viewer)
af_add_catch_test(golden test_golden "~[shared-data]~[regressions]~[cli-fuzz]~[screenshots]~[input-ranges]")
af_add_shared_data_test(golden_shared_data test_golden "[shared-data]")
# The command-line regression corpus (tests/data/cli_regressions), its own entry so CI names it.
target_sources(test_golden PRIVATE test_cli_regressions.cpp)
af_add_catch_test(cli_regressions test_golden "[regressions]")
# The documented input ranges (docs/INPUT_RANGES.md), probed row by row on the binaries.
target_sources(test_golden PRIVATE test_cli_input_ranges.cpp)
af_add_catch_test(input_ranges test_golden "[input-ranges]")
# The seeded fuzzer of the command line (AF_CLI_FUZZ_EXECUTIONS, default 60; AF_CLI_FUZZ_SEED).
target_sources(test_golden PRIVATE test_cli_fuzz.cpp)
af_add_catch_test(cli_fuzz test_golden "[cli-fuzz]")
# The viewer's screenshots under Xvfb, their own entry: skipped (exit 77) without xvfb-run.
target_sources(test_golden PRIVATE test_viewer.cpp)
add_test(NAME viewer_screenshots COMMAND test_golden "[screenshots]")
set_tests_properties(viewer_screenshots PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "AF_REQUIRE_PROGRAM=xvfb-run")
