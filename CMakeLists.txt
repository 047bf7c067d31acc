cmake_minimum_required(VERSION 3.25)
project(shader_grader VERSION 0.7.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# One warning set for the whole tree, for GCC and clang. Warnings are errors in CI's builds only
# (.ci/run sets GRADER_WERROR=1, which scripts/build and scripts/bundle turn into this option),
# never in a build a user or a packager starts (the README's commands, a plain cmake,
# scripts/package, scripts/bundle): another compiler or optimisation level may warn where ours
# does not.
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
# No OSMesa at build time: the osmesa backend loads libOSMesa with dlopen when asked for
# (docs/platform.md section 2), since Mesa removed OSMesa after 25.0.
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
# A portable grader (scripts/bundle, the Gradescope zip): libstdc++, libgcc and zlib linked in
# statically and toml++ and tinyobjloader compiled in from their headers, so that it needs no
# more of the machine it runs on than glibc and EGL (Ubuntu 22.04 has them).
option(GRADER_PORTABLE "Link the C++ run time, toml++, tinyobjloader and zlib into the grader" OFF)
# zlib packs the pixels a report's readout reads (report/images.h, pixel_data_path); the
# portable grader links its static library (zlib1g-dev has it), so it needs no libz.so.
if(GRADER_PORTABLE)
  set(ZLIB_USE_STATIC_LIBS ON)
endif()
find_package(ZLIB REQUIRED)
# `grader serve` (grader/src/serve/, docs/serve.md): libmicrohttpd for HTTP, libseccomp for
# the workers' syscall filter. Left out of the portable grader (the Gradescope zip grades, it
# does not serve), which needs no more of its machine than glibc and EGL.
option(GRADER_SERVE "Build grader serve (libmicrohttpd, libseccomp)" ON)
if(GRADER_PORTABLE)
  set(GRADER_SERVE OFF)
endif()
if(GRADER_SERVE)
  pkg_check_modules(MHD REQUIRED IMPORTED_TARGET libmicrohttpd>=0.9.71)
  pkg_check_modules(SECCOMP REQUIRED IMPORTED_TARGET libseccomp>=2.5)
endif()
add_library(grader_toml INTERFACE)
add_library(grader_tinyobj INTERFACE)
if(GRADER_PORTABLE)
  add_link_options(-static-libstdc++ -static-libgcc)
  get_target_property(toml_include tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(grader_toml SYSTEM INTERFACE ${toml_include})
  target_compile_definitions(grader_toml INTERFACE TOML_HEADER_ONLY=1)
  get_target_property(tinyobj_include tinyobjloader::tinyobjloader INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(grader_tinyobj SYSTEM INTERFACE ${tinyobj_include})
else()
  target_link_libraries(grader_toml INTERFACE tomlplusplus::tomlplusplus)
  target_link_libraries(grader_tinyobj INTERFACE tinyobjloader::tinyobjloader)
endif()

include(CTest)  # defines BUILD_TESTING, which the test hooks below follow

# Test hooks (GRADER_FAULT_INJECTION: a worker that crashes, hangs or runs out of memory on
# purpose) are compiled only into builds with the tests; an installed or Release grader has none.
option(GRADER_TEST_HOOKS "Compile the fault-injection hooks the tests use" ${BUILD_TESTING})

# Installed paths (GNUInstallDirs): the grader's data and its images module have folders of
# their own.
# The docs under the package's name, as Debian keeps them (/usr/share/doc/shader-grader).
set(CMAKE_INSTALL_DOCDIR "share/doc/shader-grader" CACHE PATH "Documentation (DATAROOTDIR/doc/shader-grader)")
include(GNUInstallDirs)
set(GRADER_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/shader-grader")
set(GRADER_INSTALL_MODULEDIR "${CMAKE_INSTALL_LIBDIR}/shader-grader")

add_subdirectory(grader)

# `cpack -G DEB` (scripts/package): a .deb whose dependencies dpkg-shlibdeps reads from the
# binaries, plus Mesa's drivers, which EGL loads at run time where no linker sees them.
set(CPACK_PACKAGE_NAME "shader-grader")
set(CPACK_PACKAGE_VENDOR "shader-grader")
set(CPACK_PACKAGE_CONTACT "shader-grader maintainers <shader-grader@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Grades GLSL lighting assignments and says which term of the Phong model is wrong")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libgl1-mesa-dri, libegl-mesa0")
# OSMesa only for `--backend osmesa`, loaded at run time (docs/platform.md section 2); newer
# Debian has none.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libosmesa6")
set(CPACK_DEBIAN_PACKAGE_SECTION "education")
set(CPACK_GENERATOR "DEB")
include(CPack)

# Fuzzer binaries (scripts/fuzz): the tree compiled with AFL++'s compiler, nothing else.
option(GRADER_FUZZ "Build the fuzz targets (needs AFL++: scripts/fuzz)" OFF)
if(GRADER_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(BUILD_TESTING)
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()
