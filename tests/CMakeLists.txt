# One test binary; the folders mirror grader/src/.
file(GLOB GRADER_TEST_SOURCES CONFIGURE_DEPENDS */*_test.cpp)
add_executable(grader_tests ${GRADER_TEST_SOURCES} fuzz/targets.cpp)
target_link_libraries(grader_tests PRIVATE grader_lib GTest::gtest GTest::gtest_main)
target_include_directories(grader_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(grader_tests PRIVATE
  GRADER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRADER_BINARY="$<TARGET_FILE:grader>"
  GRADER_BUILD_DIR="${PROJECT_BINARY_DIR}"
  CMAKE_COMMAND="${CMAKE_COMMAND}")
add_dependencies(grader_tests grader)
set_target_properties(grader_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
# cmark, the reference CommonMark parser (libcmark-dev, `scripts/setup-deps --for-tests`): the
# hostile-output test renders every Markdown text the grader writes and counts the links, images,
# headings and raw HTML in it. Without it that one test is skipped and says why.
# (pkg-config, not cmark's CMake config: that one also demands the `cmark` program.)
pkg_check_modules(CMARK IMPORTED_TARGET libcmark)
if(CMARK_FOUND)
  target_link_libraries(grader_tests PRIVATE PkgConfig::CMARK)
  target_compile_definitions(grader_tests PRIVATE GRADER_HAVE_CMARK=1)
else()
  message(STATUS "libcmark not found: the test that renders Markdown with a CommonMark parser is skipped "
                 "(scripts/setup-deps --for-tests installs it)")
endif()
include(GoogleTest)
# Labels, so that a part runs alone: `ctest -L unit` (seconds: no process of the grader's
# own, no class), `-L e2e` (the grader run as a person runs it), `-L browser` (Chromium),
# `-L slow` (the ones that take longest); `-LE slow` leaves those out. `-L` takes a regular
# expression, so one label each serves: e2e-slow is e2e and slow (a list of labels does not
# pass through gtest_discover_tests' PROPERTIES).
set(GRADER_E2E_SLOW "CliTest.*:GradeTest.*:GradeClass.*:EveryTask/SoftpipeTest.*:TermScaling.*:Mutate.*:FeaturedSetup.*:BasePass.*:Shipped/BasePassTask.*")
set(GRADER_E2E_FAST "Submissions/SampleTest.*:SampleCorpus.*:Courses.*:Install.*:FrameworkCopy.*:FrameworkStudent.*")
set(GRADER_BROWSER "BrowserTest.*")
set(GRADER_BENCH "BenchTest.*")
gtest_discover_tests(grader_tests DISCOVERY_TIMEOUT 60
  TEST_FILTER "*-${GRADER_E2E_SLOW}:${GRADER_E2E_FAST}:${GRADER_BROWSER}:${GRADER_BENCH}"
  PROPERTIES TIMEOUT 300 LABELS unit)
gtest_discover_tests(grader_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${GRADER_E2E_FAST}"
  PROPERTIES TIMEOUT 300 LABELS e2e)
gtest_discover_tests(grader_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${GRADER_E2E_SLOW}"
  PROPERTIES TIMEOUT 300 LABELS e2e-slow)
gtest_discover_tests(grader_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${GRADER_BROWSER}"
  PROPERTIES TIMEOUT 300 LABELS e2e-browser)
gtest_discover_tests(grader_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${GRADER_BENCH}"
  PROPERTIES TIMEOUT 300 LABELS slow)

# The layers' walls (grader/CMakeLists.txt): a header of a layer a layer may not use is not
# found when it is compiled, and what it may use is.
function(layer_probe name layer expect)
  add_test(NAME layers.${name}
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++23 -fsyntax-only -I${PROJECT_SOURCE_DIR}/grader/include
            -I${PROJECT_BINARY_DIR}/layers/${layer} ${CMAKE_CURRENT_SOURCE_DIR}/layers/${name}.cpp)
  set_tests_properties(layers.${name} PROPERTIES LABELS unit)
  if(expect)
    set_tests_properties(layers.${name} PROPERTIES PASS_REGULAR_EXPRESSION "${expect}: No such file")
  endif()
endfunction()
layer_probe(judge_includes_its_layers judge "")
layer_probe(judge_includes_engine judge "engine/engine.h")
layer_probe(report_includes_engine report "engine/engine.h")
layer_probe(report_includes_session report "session/isolate.h")
layer_probe(session_includes_classroom session "classroom/bulk.h")
layer_probe(classroom_includes_checks classroom "checks/mutate.h")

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
