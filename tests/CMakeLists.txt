# The tests, a binary per kind, and the kind is where a test lives: its label comes from its
# folder, so a new test file is labelled by where it is put, never by a list kept by hand.
#   unit         every folder that mirrors grader/src/ (seconds: no process of the grader's own, no class)
#   e2e          tests/e2e/: the grader run as a person runs it
#   e2e-slow     tests/e2e/slow/: the ones that take longest (classes, every sample three ways, mutants)
#   e2e-browser  tests/e2e/browser/: the pages in Chromium
#   slow         tests/bench/: `grader bench` itself
# `ctest -L unit` runs one kind; `-L` takes a regular expression, so `-L e2e` runs all three e2e
# kinds and `-LE slow` leaves out e2e-slow and slow.
file(GLOB GRADER_UNIT_TESTS CONFIGURE_DEPENDS */*_test.cpp)
list(FILTER GRADER_UNIT_TESTS EXCLUDE REGEX "/tests/(e2e|bench)/")
file(GLOB GRADER_E2E_TESTS CONFIGURE_DEPENDS e2e/*_test.cpp)
file(GLOB GRADER_E2E_SLOW_TESTS CONFIGURE_DEPENDS e2e/slow/*_test.cpp)
file(GLOB GRADER_BROWSER_TESTS CONFIGURE_DEPENDS e2e/browser/*_test.cpp)
file(GLOB GRADER_BENCH_TESTS CONFIGURE_DEPENDS bench/*_test.cpp)
# cmark, the reference CommonMark parser (libcmark-dev, `scripts/setup-deps --for-tests`): the
# hostile-output test renders every Markdown text the grader writes and counts the links, images,
# headings and raw HTML in it. Without it that one test is skipped and says why.
# (pkg-config, not cmark's CMake config: that one also demands the `cmark` program.)
pkg_check_modules(CMARK IMPORTED_TARGET libcmark)
if(NOT CMARK_FOUND)
  message(STATUS "libcmark not found: the test that renders Markdown with a CommonMark parser is skipped "
                 "(scripts/setup-deps --for-tests installs it)")
endif()
include(GoogleTest)
# grader_test_binary(NAME LABEL source...): bin/NAME of those tests, each a ctest test with LABEL.
function(grader_test_binary name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE grader_lib GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    GRADER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRADER_BINARY="$<TARGET_FILE:grader>"
    GRADER_BUILD_DIR="${PROJECT_BINARY_DIR}"
    CMAKE_COMMAND="${CMAKE_COMMAND}")
  if(CMARK_FOUND)
    target_link_libraries(${name} PRIVATE PkgConfig::CMARK)
    target_compile_definitions(${name} PRIVATE GRADER_HAVE_CMARK=1)
  endif()
  add_dependencies(${name} grader)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
  # The unit tests run with glibc filling every block it hands out and takes back
  # (MALLOC_PERTURB_): a read of freed memory then fails here, not by chance on another machine
  # (docs/building.md section 3). Nothing measurable for them under ctest; the e2e tests, which
  # grade whole classes in child processes, would take a third more.
  set(environment "")
  if(label STREQUAL "unit")
    set(environment ENVIRONMENT "MALLOC_PERTURB_=165")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS ${label} ${environment})
endfunction()
grader_test_binary(grader_tests unit ${GRADER_UNIT_TESTS} fuzz/targets.cpp)
target_link_libraries(grader_tests PRIVATE ZLIB::ZLIB)  # reads the readout's pixels back (report/images_test)
grader_test_binary(grader_e2e_tests e2e ${GRADER_E2E_TESTS})
grader_test_binary(grader_e2e_slow_tests e2e-slow ${GRADER_E2E_SLOW_TESTS})
# libcurl (libcurl4-openssl-dev, `scripts/setup-deps --for-tests`): the tests of `grader serve`
# send real HTTP requests with it (tests/support/serve_client.h). Without it they are skipped
# and say why.
if(GRADER_SERVE)
  pkg_check_modules(CURL IMPORTED_TARGET libcurl)
  if(CURL_FOUND)
    foreach(binary grader_e2e_tests grader_e2e_slow_tests)
      target_link_libraries(${binary} PRIVATE PkgConfig::CURL)
      target_compile_definitions(${binary} PRIVATE GRADER_HAVE_CURL=1)
    endforeach()
  else()
    message(STATUS "libcurl not found: the tests of grader serve are skipped "
                   "(scripts/setup-deps --for-tests installs it)")
  endif()
endif()
grader_test_binary(grader_browser_tests e2e-browser ${GRADER_BROWSER_TESTS})
grader_test_binary(grader_bench_tests slow ${GRADER_BENCH_TESTS})

# The layers' walls (grader/CMakeLists.txt), a probe for every layer. A header out of a layer's
# view is not found when it is compiled (layer_probe); a header in its view that the layer does
# not name, seen only because the headers of a layer it uses include it, stops the include
# check (layer_include_probe). Each probe is one include, written into the build folder.
function(layer_probe layer header)
  string(MAKE_C_IDENTIFIER "${layer}_includes_${header}" name)
  set(probe "${CMAKE_CURRENT_BINARY_DIR}/layers/${name}.cpp")
  file(WRITE "${probe}" "// Must not compile: ${layer} cannot reach ${header}.\n#include \"${header}\"\n")
  add_test(NAME layers.${name}
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++23 -fsyntax-only -I${PROJECT_SOURCE_DIR}/grader/include
            -I${PROJECT_BINARY_DIR}/layers/${layer} "${probe}")
  set_tests_properties(layers.${name} PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "${header}: No such file")
endfunction()
function(layer_include_probe layer header)
  string(MAKE_C_IDENTIFIER "${layer}_names_${header}" name)
  set(probe "${CMAKE_CURRENT_BINARY_DIR}/layers/${name}.cpp")
  file(WRITE "${probe}" "// Must stop the include check: ${layer} does not name its layer.\n#include \"${header}\"\n")
  get_property(uses GLOBAL PROPERTY GRADER_USES_${layer})
  string(REPLACE ";" "|" uses "${uses}")
  string(REGEX REPLACE "/.*" "" folder "${header}")
  add_test(NAME layers.${name}
    COMMAND ${CMAKE_COMMAND} -DLAYER=${layer} -DALLOWED=${uses} -DFILES=${probe}
            -P ${PROJECT_SOURCE_DIR}/grader/cmake/layer_includes.cmake)
  set_tests_properties(layers.${name} PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "${name}.cpp:2: the ${layer} layer includes ${folder}/, which it may not use")
endfunction()
layer_probe(core spec/task.h)
layer_probe(spec scene/mesh.h)
layer_probe(scene plan/plan.h)
layer_probe(frontend scene/mesh.h)
layer_probe(plan engine/engine.h)
layer_probe(engine judge/judge.h)
layer_include_probe(engine spec/task.h)
layer_probe(judge engine/engine.h)
layer_include_probe(judge scene/mesh.h)
layer_probe(oracle judge/judge.h)
layer_probe(report engine/engine.h)
layer_probe(report session/isolate.h)
layer_include_probe(report plan/plan.h)
layer_include_probe(session images/image_module.h)
layer_probe(session classroom/bulk.h)
layer_probe(classroom checks/mutate.h)
layer_include_probe(classroom engine/engine.h)
layer_probe(checks bench/bench.h)
layer_include_probe(checks engine/engine.h)
layer_probe(bench console/check.h)
layer_include_probe(bench judge/judge.h)
layer_probe(console bench/bench.h)
layer_include_probe(console engine/engine.h)
layer_include_probe(cli engine/engine.h)
layer_include_probe(cli judge/judge.h)
# What a layer may use compiles (so that the failures beside it are about layers).
add_test(NAME layers.judge_includes_its_layers
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++23 -fsyntax-only -I${PROJECT_SOURCE_DIR}/grader/include
          -I${PROJECT_BINARY_DIR}/layers/judge ${CMAKE_CURRENT_SOURCE_DIR}/layers/judge_includes_its_layers.cpp)
set_tests_properties(layers.judge_includes_its_layers PROPERTIES LABELS unit)
# And passes the include check: the check reads lines and places as it should.
add_test(NAME layers.judge_names_its_layers
  COMMAND ${CMAKE_COMMAND} -DLAYER=judge -DALLOWED=core|plan|spec
          -DFILES=${CMAKE_CURRENT_SOURCE_DIR}/layers/judge_includes_its_layers.cpp
          -P ${PROJECT_SOURCE_DIR}/grader/cmake/layer_includes.cmake)
set_tests_properties(layers.judge_names_its_layers PROPERTIES LABELS unit)

# The public headers compile on their own, with nothing but grader/include on the path (what an
# installed library's user has).
file(GLOB GRADER_PUBLIC_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/grader/include/grader/*.h)
foreach(header IN LISTS GRADER_PUBLIC_HEADERS)
  get_filename_component(header_name ${header} NAME_WE)
  add_test(NAME public_header.${header_name}
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++23 -fsyntax-only -x c++ -I${PROJECT_SOURCE_DIR}/grader/include ${header})
  set_tests_properties(public_header.${header_name} PROPERTIES LABELS unit)
endforeach()

# glslang's public headers only: glslang 14 and later install nothing else (Debian 13, Ubuntu
# 24.04), so a private one would build on Debian 12 alone.
add_test(NAME layers.glslang_public_headers
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/glslang_public_headers.cmake)
set_tests_properties(layers.glslang_public_headers PROPERTIES LABELS unit)
