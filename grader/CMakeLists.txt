# The grading library, one static library per layer (see README.md, "Architecture"). A layer
# may include the headers of the layers it names here (LAYERS, HEADERS) and the public headers
# (include/grader/), nothing else; two walls hold it to that:
# - it compiles against a view of grader/src/ (symbolic links under the build folder) holding
#   just those layers and what their own headers include in turn, so an include of a layer out
#   of that reach (GL in the judge, processes in the report writers) is not found;
# - before it compiles, cmake/layer_includes.cmake reads its files, and an include of a layer it
#   does not name (plan/ in the report writers, whose judge/ headers include plan/) stops the
#   build at that file and line.
set(GRADER_SRC "${CMAKE_CURRENT_SOURCE_DIR}/src")
set(GRADER_LAYER_VIEWS "${PROJECT_BINARY_DIR}/layers")
set(GRADER_LAYER_CHECK "${CMAKE_CURRENT_SOURCE_DIR}/cmake/layer_includes.cmake")

# grader_layer_view(NAME folder...): the view NAME of those folders of src/.
function(grader_layer_view name)
  set(view "${GRADER_LAYER_VIEWS}/${name}")
  file(REMOVE_RECURSE "${view}")
  file(MAKE_DIRECTORY "${view}")
  foreach(folder IN LISTS ARGN)
    file(CREATE_LINK "${GRADER_SRC}/${folder}" "${view}/${folder}" SYMBOLIC)
  endforeach()
endfunction()

# grader_layer_includes(TARGET NAME FOLDER allowed...): the include check of the files of
# src/FOLDER, run before TARGET compiles and again whenever one of them changes.
function(grader_layer_includes target name folder)
  file(GLOB files CONFIGURE_DEPENDS "${GRADER_SRC}/${folder}/*.cpp" "${GRADER_SRC}/${folder}/*.h")
  string(REPLACE ";" "|" files_arg "${files}")
  string(REPLACE ";" "|" allowed_arg "${ARGN}")
  set(stamp "${GRADER_LAYER_VIEWS}/${name}.includes")
  add_custom_command(OUTPUT "${stamp}"
    COMMAND ${CMAKE_COMMAND} -DLAYER=${folder} -DALLOWED=${allowed_arg} -DFILES=${files_arg}
            -DSTAMP=${stamp} -P "${GRADER_LAYER_CHECK}"
    DEPENDS ${files} "${GRADER_LAYER_CHECK}"
    COMMENT "Checking what the ${folder} layer includes" VERBATIM)
  add_custom_target(${target}_includes DEPENDS "${stamp}")
  add_dependencies(${target} ${target}_includes)
endfunction()

# grader_layer(NAME [LAYERS layer...] [HEADERS folder...] [PUBLIC lib...] [PRIVATE lib...]):
# the library grader_NAME of src/NAME/*.cpp, linked to the grader_ libraries of LAYERS; HEADERS
# are folders whose headers it may include without linking them (images/, a loaded module).
function(grader_layer name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "LAYERS;HEADERS;PUBLIC;PRIVATE")
  # What the layer sees: itself, its layers and everything they see (their headers' includes).
  set(seen ${name} ${arg_HEADERS})
  foreach(layer IN LISTS arg_LAYERS)
    get_property(theirs GLOBAL PROPERTY GRADER_SEES_${layer})
    list(APPEND seen ${layer} ${theirs})
  endforeach()
  list(REMOVE_DUPLICATES seen)
  set_property(GLOBAL PROPERTY GRADER_SEES_${name} ${seen})
  grader_layer_view(${name} ${seen})

  file(GLOB sources CONFIGURE_DEPENDS "${GRADER_SRC}/${name}/*.cpp")
  add_library(grader_${name} STATIC ${sources})
  target_include_directories(grader_${name} PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include" PRIVATE
    "${GRADER_LAYER_VIEWS}/${name}")
  list(TRANSFORM arg_LAYERS PREPEND grader_ OUTPUT_VARIABLE layer_targets)
  target_link_libraries(grader_${name} PUBLIC ${layer_targets} ${arg_PUBLIC} PRIVATE ${arg_PRIVATE})
  grader_layer_includes(grader_${name} ${name} ${name} ${arg_LAYERS} ${arg_HEADERS})
  set_property(GLOBAL PROPERTY GRADER_USES_${name} ${arg_LAYERS} ${arg_HEADERS})
endfunction()

grader_layer(core PUBLIC glm::glm nlohmann_json::nlohmann_json)
# Where the grader's own files are (core/install_paths.h): relative to the executable in an
# installed tree, so that the tree can be moved (cmake --install --prefix, the .deb), else the
# source tree.
file(RELATIVE_PATH GRADER_DATA_FROM_BIN "${CMAKE_INSTALL_FULL_BINDIR}"
  "${CMAKE_INSTALL_PREFIX}/${GRADER_INSTALL_DATADIR}")
file(RELATIVE_PATH GRADER_MODULE_FROM_BIN "${CMAKE_INSTALL_FULL_BINDIR}"
  "${CMAKE_INSTALL_PREFIX}/${GRADER_INSTALL_MODULEDIR}")
target_compile_definitions(grader_core PRIVATE GRADER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRADER_DATA_FROM_BIN="${GRADER_DATA_FROM_BIN}" GRADER_MODULE_FROM_BIN="${GRADER_MODULE_FROM_BIN}")
grader_layer(spec LAYERS core PRIVATE grader_toml)
grader_layer(scene LAYERS core spec PRIVATE grader_tinyobj)
if(GRADER_PORTABLE)  # tinyobjloader's implementation, from its header (CMakeLists.txt, GRADER_PORTABLE)
  target_sources(grader_scene PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/portable/tinyobjloader.cpp")
  set_source_files_properties("${CMAKE_CURRENT_SOURCE_DIR}/portable/tinyobjloader.cpp" PROPERTIES
    COMPILE_OPTIONS "-w")  # their code, not ours: no warnings of ours apply
endif()
grader_layer(frontend LAYERS core spec
  PRIVATE glslang::glslang glslang::glslang-default-resource-limits)
grader_layer(plan LAYERS core scene spec)
grader_layer(engine LAYERS core scene PRIVATE PkgConfig::EGL ${CMAKE_DL_LIBS})  # OSMesa: dlopen
grader_layer(judge LAYERS core plan spec)
grader_layer(oracle LAYERS core scene spec)
grader_layer(report LAYERS core judge HEADERS images PRIVATE ${CMAKE_DL_LIBS} ZLIB::ZLIB)
# Every report says which grader wrote it (project(VERSION) above).
target_compile_definitions(grader_report PRIVATE GRADER_VERSION="${PROJECT_VERSION}")
# The runner, one folder per job: one submission's session (and a child process that watches
# it), a class graded by a pool of such processes, and the task's own checks, which grade their
# samples and mutants as a class. All three share the namespace grader::runner.
grader_layer(session LAYERS core spec frontend scene plan engine judge oracle report
  PRIVATE Threads::Threads)
# The declared-model warning kept in the render cache is keyed by the version that made it.
target_compile_definitions(grader_session PRIVATE GRADER_VERSION="${PROJECT_VERSION}")
grader_layer(classroom LAYERS session report PRIVATE Threads::Threads)
grader_layer(checks LAYERS classroom session core spec frontend scene plan judge oracle report
  PRIVATE grader_toml)
grader_layer(bench LAYERS checks classroom session core spec scene plan engine report)
# `grader init`: a task folder from a reference's shaders (roles guessed, the model fitted).
grader_layer(init LAYERS checks session core spec frontend)
# What the commands print for people and the files `check` leaves: the runner's results on the
# terminal, through the report writers.
grader_layer(console LAYERS checks classroom report spec init)
# `grader serve` (docs/serve.md): the HTTP side, the worker processes that grade, their sandbox.
if(GRADER_SERVE)
  grader_layer(serve LAYERS classroom session report spec core engine PRIVATE PkgConfig::MHD PkgConfig::SECCOMP
    Threads::Threads)
endif()
if(GRADER_TEST_HOOKS)
  target_compile_definitions(grader_classroom PRIVATE GRADER_TEST_HOOKS=1)
endif()

# Everything, for the tests and the fuzzers, which may include any header.
add_library(grader_lib INTERFACE)
target_link_libraries(grader_lib INTERFACE grader_bench grader_console)
if(GRADER_SERVE)
  target_link_libraries(grader_lib INTERFACE grader_serve)
  target_compile_definitions(grader_lib INTERFACE GRADER_HAVE_SERVE=1)
endif()
target_include_directories(grader_lib INTERFACE "${GRADER_SRC}")

# Image files (PNG/EXR through OpenImageIO) live in a module that is loaded only when images
# are written: linking OpenImageIO costs ~0.4 s of start-up per process (docs/platform.md).
add_library(grader_images MODULE src/images/oiio_writer.cpp)
target_include_directories(grader_images PRIVATE src)
target_link_libraries(grader_images PRIVATE PkgConfig::OIIO)
set_target_properties(grader_images PROPERTIES PREFIX "" OUTPUT_NAME "grader_images"
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

# The command line: it includes the layers it calls (not the engine, the judge or the front
# end), and sees what their headers include.
set(GRADER_CLI_LAYERS bench checks classroom console core report session spec)
if(GRADER_SERVE)
  list(APPEND GRADER_CLI_LAYERS serve)
endif()
set(cli_sees cli)
foreach(layer IN LISTS GRADER_CLI_LAYERS)
  get_property(theirs GLOBAL PROPERTY GRADER_SEES_${layer})
  list(APPEND cli_sees ${layer} ${theirs})
endforeach()
list(REMOVE_DUPLICATES cli_sees)
grader_layer_view(cli ${cli_sees})
set(cli_view "${GRADER_LAYER_VIEWS}/cli")
add_executable(grader src/cli/main.cpp)
target_include_directories(grader PRIVATE "${cli_view}")
target_link_libraries(grader PRIVATE grader_bench grader_console CLI11::CLI11)
if(GRADER_SERVE)
  target_link_libraries(grader PRIVATE grader_serve)
  target_compile_definitions(grader PRIVATE GRADER_HAVE_SERVE=1)
endif()
target_compile_definitions(grader PRIVATE GRADER_VERSION="${PROJECT_VERSION}")
# serve/ is named even where it is not built (the portable grader): main.cpp's includes of it
# stand behind GRADER_HAVE_SERVE, which the include check, reading text, does not see.
set(cli_allowed ${GRADER_CLI_LAYERS})
if(NOT GRADER_SERVE)
  list(APPEND cli_allowed serve)
endif()
grader_layer_includes(grader cli cli ${cli_allowed})
set_property(GLOBAL PROPERTY GRADER_USES_cli ${GRADER_CLI_LAYERS})
set_target_properties(grader PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
add_dependencies(grader grader_images)
if(GRADER_PORTABLE)  # glibc 2.35 is enough (CMakeLists.txt, GRADER_PORTABLE)
  target_sources(grader PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/portable/glibc_compat.cpp")
endif()

# `cmake --install` (docs/building.md, "Installing"): the grader, its images module, and the
# tasks, references and sample submissions it grades with, under the GNUInstallDirs paths. The
# components (grader, images, data, docs) let the portable bundle leave the module out.
install(TARGETS grader RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT grader)
install(TARGETS grader_images LIBRARY DESTINATION "${GRADER_INSTALL_MODULEDIR}" COMPONENT images)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/tasks" "${PROJECT_SOURCE_DIR}/reference"
  "${PROJECT_SOURCE_DIR}/submissions" DESTINATION "${GRADER_INSTALL_DATADIR}" COMPONENT data)
install(FILES "${PROJECT_SOURCE_DIR}/README.md" DESTINATION "${CMAKE_INSTALL_DOCDIR}" COMPONENT docs)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/docs" DESTINATION "${CMAKE_INSTALL_DOCDIR}" COMPONENT docs)
