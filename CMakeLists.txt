cmake_minimum_required(VERSION 3.25)
project(shader_grader VERSION 0.7.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# One warning set for the whole tree. Warnings are errors in the project's own builds
# (scripts/build and CI turn this on), not in a user's or a packager's: another compiler or
# optimisation level may warn where ours does not.
option(GRADER_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(GRADER_WARNINGS_AS_ERRORS)
  add_compile_options(-Werror)
endif()

# Dependencies: Debian packages only (see docs/building.md, scripts/setup-deps).
find_package(Threads REQUIRED)  # must come before glslang: its targets use Threads::Threads
find_package(PkgConfig REQUIRED)
# EGL through pkg-config, not find_package(OpenGL COMPONENTS EGL): FindOpenGL also demands
# libOpenGL.so (libopengl-dev), which the grader never links (it loads GL functions itself).
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(glm CONFIG REQUIRED)
# glslang 12 or later: its version file accepts only the same major version, so a plain
# "glslang 12" would refuse Ubuntu 24.04's glslang 14 (the Gradescope image).
find_package(glslang CONFIG REQUIRED)
if(glslang_VERSION VERSION_LESS 12)
  message(FATAL_ERROR "glslang ${glslang_VERSION} found; the grader needs glslang 12 or later")
endif()
# OpenImageIO through pkg-config: Debian's CMake config of it refuses to load unless its
# command-line tools (openimageio-tools, which pulls in Qt) are installed, and it names an
# include folder of OpenCV that is not.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO>=2.4)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)

include(CTest)  # defines BUILD_TESTING, which the test hooks below follow

# Test hooks (GRADER_FAULT_INJECTION: a worker that crashes, hangs or runs out of memory on
# purpose) are compiled only into builds with the tests; an installed or Release grader has none.
option(GRADER_TEST_HOOKS "Compile the fault-injection hooks the tests use" ${BUILD_TESTING})

add_subdirectory(grader)

# Fuzzer binaries (scripts/fuzz): the tree compiled with AFL++'s compiler, nothing else.
option(GRADER_FUZZ "Build the fuzz targets (needs AFL++: scripts/fuzz)" OFF)
if(GRADER_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(BUILD_TESTING)
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()
