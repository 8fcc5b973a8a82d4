# C-arm geometry (model, calibration, pose files). CPU only, double precision.
add_library(af_geometry STATIC
  carm_pose.cpp
  carm_pose_json.cpp
  carm_geometry.cpp
  camera.cpp
  calibration.cpp
  calibration_json.cpp
  calibration_synthetic.cpp
  json_util.cpp
)
target_link_libraries(af_geometry PUBLIC af_core nlohmann_json::nlohmann_json PRIVATE af_io)
