find_package(Catch2 REQUIRED)

# Shared test main: Catch2 session plus the "skip loudly" rule for tests that need
# ../shared/data (exit code 77, which ctest reports as skipped, never as passed).
add_library(af_test_main STATIC support/catch_main.cpp support/test_paths.cpp support/special_files.cpp
  support/tube_volume.cpp support/sampling_mask.cpp)
target_include_directories(af_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(af_test_main PUBLIC Catch2::Catch2 af_core)
target_compile_definitions(af_test_main PRIVATE
  AF_DEFAULT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  AF_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# af_add_catch_test(<ctest name> <executable> [<catch test spec>...])
function(af_add_catch_test name exe)
  add_test(NAME ${name} COMMAND ${exe} ${ARGN})
endfunction()

# af_add_shared_data_test: the same, but the binary exits 77 (skipped) when ../shared/data
# (or $AF_SHARED_DATA) is missing.
function(af_add_shared_data_test name exe)
  add_test(NAME ${name} COMMAND ${exe} ${ARGN})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "AF_REQUIRE_SHARED_DATA=1")
endfunction()

add_subdirectory(unit/core)
foreach(module io sim geometry segmentation analysis fluoro registration scene stress render angioscopy motion session)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${module}/CMakeLists.txt)
    add_subdirectory(unit/${module})
  endif()
endforeach()
add_subdirectory(gpu)
if(TARGET angiofuse)
  add_subdirectory(golden)
endif()
