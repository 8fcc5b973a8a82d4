add_executable(angiofuse
  angiofuse/main.cpp
  angiofuse/json_output.cpp
  angiofuse/cmd_info.cpp
  angiofuse/cmd_phantom.cpp
  angiofuse/cmd_carm.cpp
  angiofuse/cmd_demo.cpp
)
target_include_directories(angiofuse PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(angiofuse PRIVATE af_render af_geometry af_sim af_io af_vk af_core
  CLI11::CLI11 nlohmann_json::nlohmann_json)
