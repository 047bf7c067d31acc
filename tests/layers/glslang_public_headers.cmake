# Fails when a source of the project includes a glslang header that glslang 14 and later do not
# install (KhronosGroup/glslang pull request 3397: only the public headers are installed; Debian
# 13 and Ubuntu 24.04 ship those alone). Run by ctest as layers.glslang_public_headers:
#   cmake -DROOT=<source folder> -P tests/layers/glslang_public_headers.cmake
# The list is what glslang 15.1 installs (docs/platform.md, "glslang").
cmake_minimum_required(VERSION 3.22)
set(public
  "glslang/Public/ShaderLang.h" "glslang/Public/ResourceLimits.h" "glslang/Public/resource_limits_c.h"
  "glslang/Include/ResourceLimits.h" "glslang/Include/glslang_c_interface.h"
  "glslang/Include/glslang_c_shader_types.h" "glslang/Include/visibility.h"
  "glslang/MachineIndependent/Versions.h" "glslang/build_info.h"
  "glslang/SPIRV/GlslangToSpv.h" "glslang/SPIRV/Logger.h" "glslang/SPIRV/SPVRemapper.h"
  "glslang/SPIRV/SpvTools.h" "glslang/SPIRV/disassemble.h" "glslang/SPIRV/spirv.hpp")
file(GLOB_RECURSE sources LIST_DIRECTORIES false
  "${ROOT}/grader/*.cpp" "${ROOT}/grader/*.h" "${ROOT}/tests/*.cpp" "${ROOT}/tests/*.h")
set(bad "")
foreach(source IN LISTS sources)
  file(STRINGS "${source}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]glslang/")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*$" "\\1" header "${line}")
    if(NOT header IN_LIST public)
      file(RELATIVE_PATH where "${ROOT}" "${source}")
      string(APPEND bad "  ${where}: ${header}\n")
    endif()
  endforeach()
endforeach()
if(bad)
  message(FATAL_ERROR "glslang headers that newer glslang does not install (use its public API):\n${bad}")
endif()
message(STATUS "every glslang header included is a public one (${CMAKE_CURRENT_LIST_FILE})")
