# One test binary; the folders mirror grader/src/.
file(GLOB GRADER_TEST_SOURCES CONFIGURE_DEPENDS */*_test.cpp)
add_executable(grader_tests ${GRADER_TEST_SOURCES} fuzz/targets.cpp)
target_link_libraries(grader_tests PRIVATE grader_lib GTest::gtest GTest::gtest_main)
target_include_directories(grader_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(grader_tests PRIVATE
  GRADER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRADER_BINARY="$<TARGET_FILE:grader>")
add_dependencies(grader_tests grader)
set_target_properties(grader_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
include(GoogleTest)
gtest_discover_tests(grader_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The layers' walls (grader/CMakeLists.txt): a header of a layer a layer may not use is not
# found when it is compiled, and what it may use is.
function(layer_probe name layer expect)
  add_test(NAME layers.${name}
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++23 -fsyntax-only -I${PROJECT_SOURCE_DIR}/grader/include
            -I${PROJECT_BINARY_DIR}/layers/${layer} ${CMAKE_CURRENT_SOURCE_DIR}/layers/${name}.cpp)
  if(expect)
    set_tests_properties(layers.${name} PROPERTIES PASS_REGULAR_EXPRESSION "${expect}: No such file")
  endif()
endfunction()
layer_probe(judge_includes_its_layers judge "")
layer_probe(judge_includes_engine judge "engine/engine.h")
layer_probe(report_includes_engine report "engine/engine.h")
layer_probe(report_includes_runner report "runner/isolate.h")
