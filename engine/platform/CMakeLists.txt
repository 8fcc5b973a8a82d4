# GLFW window, surface and input for the viewer: the only module that includes GLFW.
add_library(af_platform STATIC window.cpp)
target_include_directories(af_platform PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(af_platform PUBLIC af_core Vulkan::Vulkan PRIVATE glfw af_warnings)
