cmake_minimum_required(VERSION 3.25)
project(angiofuse VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AF_BUILD_TESTS "Build the test suites" ON)
option(AF_FUZZ "libFuzzer build (clang): engine compiled with fuzzer-no-link,address,undefined; build target af_fuzz_all (tools/fuzz.sh)" OFF)
set(AF_SANITIZER "" CACHE STRING "Sanitizer build: '', 'address' (ASan+UBSan) or 'thread' (TSan)")

# Every dependency is a Debian 12 package (tools/install-deps.sh); nothing is downloaded.
find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
find_package(ZLIB REQUIRED)
# PNG frames are read through libpng itself (engine/io/png_reader.h says why).
find_package(PNG REQUIRED)
# Debian 12's NIFTIConfig.cmake points at /usr/lib/libznz.so.3.0.0, which the package installs
# under the multiarch folder instead, so the config is unusable: import the libraries directly.
find_path(NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(NIFTI2_LIBRARY nifti2 REQUIRED)
find_library(NIFTI_ZNZ_LIBRARY znz REQUIRED)
add_library(NIFTI::znz UNKNOWN IMPORTED)
set_target_properties(NIFTI::znz PROPERTIES IMPORTED_LOCATION ${NIFTI_ZNZ_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${NIFTI_INCLUDE_DIR} INTERFACE_COMPILE_DEFINITIONS HAVE_ZLIB
  INTERFACE_LINK_LIBRARIES ZLIB::ZLIB)
add_library(NIFTI::nifti2 UNKNOWN IMPORTED)
set_target_properties(NIFTI::nifti2 PROPERTIES IMPORTED_LOCATION ${NIFTI2_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${NIFTI_INCLUDE_DIR} INTERFACE_LINK_LIBRARIES "NIFTI::znz;m")
find_package(GDCM REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc videoio)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(glfw3 REQUIRED)  # the viewer's window (engine/platform only)
# The viewer's panels: Debian's libimgui-dev (pkg-config "imgui"); its GLFW and Vulkan backends
# are sources in the package's examples, compiled by engine/platform.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI IMPORTED_TARGET imgui)
if(NOT IMGUI_FOUND)
  message(FATAL_ERROR "Dear ImGui not found (pkg-config imgui): install libimgui-dev (tools/install-deps.sh)")
endif()
set(AF_IMGUI_BACKENDS_DIR /usr/share/doc/libimgui-dev/examples/backends CACHE PATH
    "folder holding Dear ImGui's imgui_impl_glfw.cpp and imgui_impl_vulkan.cpp")
foreach(backend imgui_impl_glfw.cpp imgui_impl_vulkan.cpp)
  if(NOT EXISTS ${AF_IMGUI_BACKENDS_DIR}/${backend})
    if(EXISTS ${AF_IMGUI_BACKENDS_DIR}/${backend}.gz)
      message(FATAL_ERROR "${AF_IMGUI_BACKENDS_DIR}/${backend} is gzipped; set AF_IMGUI_BACKENDS_DIR to a folder "
                          "holding it uncompressed")
    endif()
    message(FATAL_ERROR "Dear ImGui's backend ${backend} is not in ${AF_IMGUI_BACKENDS_DIR} (libimgui-dev ships it "
                        "there; set AF_IMGUI_BACKENDS_DIR)")
  endif()
endforeach()
find_path(AF_IMGUI_BACKEND_INCLUDE_DIR imgui_impl_vulkan.h PATH_SUFFIXES imgui/backends)
if(NOT AF_IMGUI_BACKEND_INCLUDE_DIR)
  message(FATAL_ERROR "Dear ImGui's backend headers (imgui/backends/imgui_impl_vulkan.h) not found: install libimgui-dev")
endif()

add_library(af_warnings INTERFACE)
target_compile_options(af_warnings INTERFACE -Wall -Wextra -Wno-missing-field-initializers)
if(AF_SANITIZER STREQUAL "address")
  target_compile_options(af_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(af_warnings INTERFACE -fsanitize=address,undefined)
elseif(AF_SANITIZER STREQUAL "thread")
  target_compile_options(af_warnings INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(af_warnings INTERFACE -fsanitize=thread)
elseif(NOT AF_SANITIZER STREQUAL "")
  message(FATAL_ERROR "AF_SANITIZER must be '', 'address' or 'thread'")
endif()

if(AF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "AF_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Shaders.cmake)
include(cmake/EmbedPresets.cmake)

# Modules, in dependency order: core <- io, vk <- geometry, sim, registration, segmentation
# <- render <- fluoro, scene, angioscopy <- apps; segmentation <- analysis <- apps; platform (GLFW
# window) <- the viewer only.
foreach(module core io vk platform geometry sim registration segmentation analysis render fluoro scene angioscopy motion)
  add_subdirectory(engine/${module})
endforeach()
add_subdirectory(apps)
add_subdirectory(tools/bench)

if(AF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(AF_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
