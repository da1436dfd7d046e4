# The mocaptopo command line: parses options, wires mocap_io to libtopo, owns logging.
# The subcommands are a library of their own so that tests can call the conversions they use.

# `info` needs only the readers: the program runs it without loading the solver (Ceres and its
# linear algebra), assimp or OpenMP: their 25 more shared libraries took 14 of its 24 ms (issue #14).
add_library(mocaptopo_info STATIC info_command.cc)
target_include_directories(mocaptopo_info PUBLIC .)
target_link_libraries(mocaptopo_info
  PUBLIC mocap_io CLI11::CLI11 spdlog::spdlog PRIVATE nlohmann_json::nlohmann_json mocaptopo_warnings)

# Finding and loading the program's own modules (the PNG renderer, the commands).
add_library(mocaptopo_modules STATIC module_symbol.cc)
target_include_directories(mocaptopo_modules PUBLIC .)
target_link_libraries(mocaptopo_modules PUBLIC ${CMAKE_DL_LIBS} PRIVATE mocaptopo_warnings)

add_library(mocaptopo_app STATIC
  batch.cc
  batch_command.cc
  convert_command.cc
  eval_command.cc
  figures.cc
  found_segments.cc
  graphviz_dot.cc
  progress_log.cc
  skeleton_command.cc
  session_experiment.cc
  segments_command.cc
  session_files.cc
  skeleton_report.cc
  solve_options.cc
  synth_command.cc
  synthetic_humanoid.cc
  synthetic_session.cc
  topology_command.cc
  topology_json.cc
  virtual_markers.cc
  virtual_markers_command.cc
)
target_include_directories(mocaptopo_app PUBLIC .)
# The version a batch's resume keys carry: a new version solves every session again. Built from
# a git checkout it names the commit too, since results change between commits of one release;
# CMake configures again when the checkout's HEAD moves, and only what includes the header is
# rebuilt.
set(MOCAPTOPO_BUILD_VERSION "${PROJECT_VERSION}")
find_package(Git QUIET)
if(GIT_FOUND)
  # Git names the files to watch: in a linked worktree .git is a file, HEAD lives in the
  # worktree's own git dir and the branch refs in the common one.
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --short=12 HEAD
                  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" RESULT_VARIABLE MOCAPTOPO_GIT_RESULT
                  OUTPUT_VARIABLE MOCAPTOPO_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(MOCAPTOPO_GIT_RESULT EQUAL 0)
    set(MOCAPTOPO_BUILD_VERSION "${PROJECT_VERSION}+g${MOCAPTOPO_COMMIT}")
    execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --git-path HEAD --git-path packed-refs
                    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE MOCAPTOPO_GIT_FILES
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    string(REPLACE "\n" ";" MOCAPTOPO_GIT_FILES "${MOCAPTOPO_GIT_FILES}")
    list(POP_FRONT MOCAPTOPO_GIT_FILES MOCAPTOPO_GIT_HEAD_FILE MOCAPTOPO_GIT_PACKED_REFS)
    cmake_path(ABSOLUTE_PATH MOCAPTOPO_GIT_HEAD_FILE BASE_DIRECTORY "${PROJECT_SOURCE_DIR}")
    set(MOCAPTOPO_GIT_WATCHED "${MOCAPTOPO_GIT_HEAD_FILE}" "${MOCAPTOPO_GIT_PACKED_REFS}")
    file(READ "${MOCAPTOPO_GIT_HEAD_FILE}" MOCAPTOPO_GIT_HEAD)
    if(MOCAPTOPO_GIT_HEAD MATCHES "^ref: ([^\n]+)")
      string(STRIP "${CMAKE_MATCH_1}" MOCAPTOPO_GIT_REF)
      execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --git-path "${MOCAPTOPO_GIT_REF}"
                      WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE MOCAPTOPO_GIT_REF_FILE
                      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      list(APPEND MOCAPTOPO_GIT_WATCHED "${MOCAPTOPO_GIT_REF_FILE}")
    endif()
    foreach(watched IN LISTS MOCAPTOPO_GIT_WATCHED)
      cmake_path(ABSOLUTE_PATH watched BASE_DIRECTORY "${PROJECT_SOURCE_DIR}")
      if(EXISTS "${watched}")
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${watched}")
      endif()
    endforeach()
  endif()
endif()
file(CONFIGURE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/generated/mocaptopo_version.h"
     CONTENT "#pragma once\n#define MOCAPTOPO_VERSION \"${MOCAPTOPO_BUILD_VERSION}\"\n")
target_include_directories(mocaptopo_app PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
# GCC 12 reports Boost's own edge iterator as maybe uninitialised inside write_graphviz.
set_source_files_properties(graphviz_dot.cc PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
find_package(PkgConfig REQUIRED)
pkg_check_modules(RSVG REQUIRED IMPORTED_TARGET librsvg-2.0 cairo)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
target_link_libraries(mocaptopo_app
  PUBLIC mocaptopo_info mocaptopo_pipeline libtopo mocap_io mocap_io_assimp CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog
  PRIVATE OpenMP::OpenMP_CXX PkgConfig::XXHASH Boost::headers mocaptopo_modules mocaptopo_warnings)

# The PNG renderer (librsvg, Cairo) is a module the figures load when they write a PNG, so that
# no other run loads its many libraries; it sits beside the executables in build/bin.
add_library(mocaptopo_png MODULE png_render.cc)
target_link_libraries(mocaptopo_png PRIVATE PkgConfig::RSVG mocaptopo_warnings)
set_target_properties(mocaptopo_png PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_compile_definitions(mocaptopo_app PRIVATE MOCAPTOPO_PNG_MODULE="$<TARGET_FILE:mocaptopo_png>")
add_dependencies(mocaptopo_app mocaptopo_png)

# Every other command is in a module the program loads when one of them runs, beside it in
# build/bin. Its static libraries' symbols stay inside it (--exclude-libs): it exports only
# mocaptopo_add_commands_of, and its load binds nothing else.
add_library(mocaptopo_commands MODULE commands_module.cc)
target_link_libraries(mocaptopo_commands PRIVATE mocaptopo_app mocaptopo_warnings)
target_include_directories(mocaptopo_commands PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_options(mocaptopo_commands PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(mocaptopo_commands PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(mocaptopo main.cc)
target_link_libraries(mocaptopo PRIVATE mocaptopo_info mocaptopo_modules mocaptopo_warnings)
target_compile_definitions(mocaptopo PRIVATE MOCAPTOPO_COMMANDS_MODULE="$<TARGET_FILE:mocaptopo_commands>")
target_include_directories(mocaptopo PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
add_dependencies(mocaptopo mocaptopo_commands)
