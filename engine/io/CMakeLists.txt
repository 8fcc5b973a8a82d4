add_library(af_io STATIC
  file_util.cpp
  output_file.cpp
  nifti_reader.cpp
  nifti_writer.cpp
  raw_volume.cpp
  dicom_slice_header.cpp
  dicom_element_walk.cpp
  dicom_series.cpp
  dicom_series_layout.cpp
  parser_protocol.cpp
  subprocess.cpp
  volume_reader.cpp
  image_io.cpp
  png_reader.cpp
  transform_json.cpp
  itk_transform.cpp
  frame_files.cpp
  mesh_io.cpp
  ply_reader.cpp
)
target_include_directories(af_io PUBLIC ${PROJECT_SOURCE_DIR}/engine)
# nlohmann_json is public: volumeInfoJson() and the transform readers take or return json.
target_link_libraries(af_io
  PUBLIC af_core nlohmann_json::nlohmann_json
  PRIVATE NIFTI::nifti2 gdcmMSFF ZLIB::ZLIB PNG::PNG opencv_core opencv_imgcodecs opencv_videoio af_warnings)
# Mesh export used to be its own library; the name stays valid for its users.
add_library(af_mesh_io ALIAS af_io)
