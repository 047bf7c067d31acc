# One test binary; the folders mirror grader/src/.
file(GLOB GRADER_TEST_SOURCES CONFIGURE_DEPENDS */*_test.cpp)
add_executable(grader_tests ${GRADER_TEST_SOURCES} fuzz/targets.cpp)
target_link_libraries(grader_tests PRIVATE grader_lib GTest::gtest GTest::gtest_main)
target_compile_definitions(grader_tests PRIVATE
  GRADER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRADER_BINARY="$<TARGET_FILE:grader>")
add_dependencies(grader_tests grader)
set_target_properties(grader_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
include(GoogleTest)
gtest_discover_tests(grader_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
