cmake_minimum_required(VERSION 3.25)
project(shader_grader LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# One warning set for the whole tree, warnings as errors.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)

# Dependencies: Debian packages only (see README.md, scripts/setup-deps).
find_package(Threads REQUIRED)  # must come before glslang: its targets use Threads::Threads
find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(glm CONFIG REQUIRED)
# glslang 12 or later: its version file accepts only the same major version, so a plain
# "glslang 12" would refuse Ubuntu 24.04's glslang 14 (the Gradescope image).
find_package(glslang CONFIG REQUIRED)
if(glslang_VERSION VERSION_LESS 12)
  message(FATAL_ERROR "glslang ${glslang_VERSION} found; the grader needs glslang 12 or later")
endif()
find_package(OpenImageIO CONFIG REQUIRED)
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_inc EXCLUDE REGEX "opencv4")  # Debian's target lists a path that is not installed
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}")
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)

add_subdirectory(grader)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()
