# The grading library: one folder per part (see README.md, "Architecture").
file(GLOB GRADER_LIB_SOURCES CONFIGURE_DEPENDS
  src/core/*.cpp src/spec/*.cpp src/frontend/*.cpp src/scene/*.cpp src/plan/*.cpp
  src/engine/*.cpp src/judge/*.cpp src/oracle/*.cpp src/report/*.cpp src/runner/*.cpp
  src/bench/*.cpp)
add_library(grader_lib STATIC ${GRADER_LIB_SOURCES})
target_include_directories(grader_lib PUBLIC include src)
target_compile_definitions(grader_lib PRIVATE GRADER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(GRADER_TEST_HOOKS)
  target_compile_definitions(grader_lib PRIVATE GRADER_TEST_HOOKS=1)
endif()
target_link_libraries(grader_lib
  PUBLIC glm::glm nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads PkgConfig::EGL PkgConfig::OSMESA glslang::glslang
          glslang::glslang-default-resource-limits tomlplusplus::tomlplusplus
          tinyobjloader::tinyobjloader ${CMAKE_DL_LIBS})

# Image files (PNG/EXR through OpenImageIO) live in a module that is loaded only when images
# are written: linking OpenImageIO costs ~0.4 s of start-up per process (docs/platform.md).
add_library(grader_images MODULE src/images/oiio_writer.cpp)
target_include_directories(grader_images PRIVATE src)
target_link_libraries(grader_images PRIVATE PkgConfig::OIIO)
set_target_properties(grader_images PROPERTIES PREFIX "" OUTPUT_NAME "grader_images"
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

add_executable(grader src/cli/main.cpp)
target_link_libraries(grader PRIVATE grader_lib CLI11::CLI11)
set_target_properties(grader PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
add_dependencies(grader grader_images)
