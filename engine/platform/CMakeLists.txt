# GLFW window, surface and input for the viewer: the only module that includes GLFW.
# Dear ImGui's GLFW and Vulkan backends are compiled from the libimgui-dev package's sources
# (found by the top-level CMakeLists.txt), not copied into the repository.
add_library(af_imgui_backends STATIC ${AF_IMGUI_BACKENDS_DIR}/imgui_impl_glfw.cpp
  ${AF_IMGUI_BACKENDS_DIR}/imgui_impl_vulkan.cpp)
target_include_directories(af_imgui_backends PUBLIC ${AF_IMGUI_BACKEND_INCLUDE_DIR})
target_compile_options(af_imgui_backends PRIVATE -w)  # upstream code: its warnings are not ours
target_link_libraries(af_imgui_backends PUBLIC PkgConfig::IMGUI Vulkan::Vulkan PRIVATE glfw)

# window_pixels.cpp draws into the window through Xlib (libx11-dev) while the window has no
# Vulkan device: Debian's libglfw3 is the X11 build, and Xvfb (the tests' display) is X11.
find_package(X11 REQUIRED)
add_library(af_platform STATIC window.cpp window_pixels.cpp imgui_layer.cpp)
target_include_directories(af_platform PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(af_platform PUBLIC af_core af_vk Vulkan::Vulkan PkgConfig::IMGUI PRIVATE af_imgui_backends glfw X11::X11 af_warnings)
