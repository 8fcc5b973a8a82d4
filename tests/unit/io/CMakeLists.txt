# Shared by test_io and make_dicom_corpus: tiny synthetic DICOM and NIfTI fixtures.
add_library(af_io_test_fixtures STATIC dicom_synth.cpp nifti_fixture.cpp)
target_include_directories(af_io_test_fixtures PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(af_io_test_fixtures PUBLIC af_core NIFTI::nifti2 gdcmMSFF ZLIB::ZLIB PRIVATE af_warnings)

add_executable(test_io
  alloc_probe.cpp
  test_nifti.cpp
  test_raw_volume.cpp
  test_dicom_series.cpp
  test_dicom_layout.cpp
  test_parser_protocol.cpp
  test_volume_reader.cpp
  test_bad_input_corpus.cpp
  test_shared_data.cpp
  test_read_faults.cpp
  test_bad_mesh_corpus.cpp
  test_output_file.cpp
  test_png_reader.cpp
  test_ply_reader.cpp
  test_itk_transform.cpp
)
target_link_libraries(test_io PRIVATE af_io_test_fixtures af_test_main af_io opencv_core opencv_imgcodecs af_warnings)
# Unit tests and the bad-input corpus always run; the real-data tests run as their own entry,
# which reports "skipped" (exit 77), never "passed", when ../shared/data is missing.
af_add_catch_test(io test_io "~[shared_data]")
af_add_shared_data_test(io_shared_data test_io "[shared_data]")

# Regenerates the DICOM folders of tests/data/bad (run by hand; see tests/data/README.md).
add_executable(make_dicom_corpus make_dicom_corpus.cpp)
target_link_libraries(make_dicom_corpus PRIVATE af_io_test_fixtures)
