# The includes of one layer, checked against the layers it declares (grader/CMakeLists.txt,
# grader_layer): a file of LAYER may include the headers of LAYER itself, of the public headers
# (grader/...) and of the folders in ALLOWED, and nothing else of grader/src/. The layer's view
# also holds what those layers' own headers include, so the compiler alone would let such an
# include through; this stops the build at it instead, naming the file and the line.
# cmake -DLAYER=judge -DALLOWED="core|plan|spec" -DFILES="a.cpp|a.h" -DSTAMP=file -P layer_includes.cmake
cmake_minimum_required(VERSION 3.20)  # today's policies (IN_LIST) in a script run with -P
string(REPLACE "|" ";" files "${FILES}")
string(REPLACE "|" ";" allowed "${ALLOWED}")
string(REPLACE "|" ", " may_use "${ALLOWED}")
if(NOT may_use)
  set(may_use "none, only the public headers")
endif()
list(APPEND allowed "${LAYER}" grader)
set(problems "")
foreach(file IN LISTS files)
  file(READ "${file}" text)
  # One list element a line: the characters CMake's lists treat specially go first.
  string(REPLACE ";" "," text "${text}")
  string(REPLACE "[" "(" text "${text}")
  string(REPLACE "]" ")" text "${text}")
  string(REPLACE "\\" "/" text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  set(number 0)
  foreach(line IN LISTS lines)
    math(EXPR number "${number} + 1")
    if(line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"([A-Za-z0-9_.]+)/")
      set(folder "${CMAKE_MATCH_1}")
      if(NOT folder IN_LIST allowed)
        string(APPEND problems "${file}:${number}: the ${LAYER} layer includes ${folder}/, which it may not "
               "use (layers it may use: ${may_use}; README.md, \"Architecture\")\n")
      endif()
    endif()
  endforeach()
endforeach()
if(problems)
  message(NOTICE "${problems}")  # as it is, a line each: FATAL_ERROR would wrap the lines
  message(FATAL_ERROR "the ${LAYER} layer includes a layer it does not name (the lines above)")
endif()
if(STAMP)
  file(TOUCH "${STAMP}")
endif()
