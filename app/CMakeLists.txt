# The mocaptopo command line: parses options, wires mocap_io to libtopo, owns logging.
# The subcommands are a library of their own so that tests can call the conversions they use.
add_library(mocaptopo_app STATIC
  batch.cc
  batch_command.cc
  convert_command.cc
  eval_command.cc
  figures.cc
  found_segments.cc
  graphviz_dot.cc
  info_command.cc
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
# The version a batch's resume keys carry: a new version solves every session again.
target_compile_definitions(mocaptopo_app PRIVATE MOCAPTOPO_VERSION="${PROJECT_VERSION}")
# GCC 12 reports Boost's own edge iterator as maybe uninitialised inside write_graphviz.
set_source_files_properties(graphviz_dot.cc PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
find_package(PkgConfig REQUIRED)
pkg_check_modules(RSVG REQUIRED IMPORTED_TARGET librsvg-2.0 cairo)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
target_link_libraries(mocaptopo_app
  PUBLIC mocaptopo_pipeline libtopo mocap_io CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog
  PRIVATE OpenMP::OpenMP_CXX PkgConfig::XXHASH Boost::headers mocaptopo_warnings ${CMAKE_DL_LIBS})

# The PNG renderer (librsvg, Cairo) is a module the figures load when they write a PNG, so that
# no other run loads its many libraries; it sits beside the executables in build/bin.
add_library(mocaptopo_png MODULE png_render.cc)
target_link_libraries(mocaptopo_png PRIVATE PkgConfig::RSVG mocaptopo_warnings)
set_target_properties(mocaptopo_png PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_compile_definitions(mocaptopo_app PRIVATE MOCAPTOPO_PNG_MODULE="$<TARGET_FILE:mocaptopo_png>")
add_dependencies(mocaptopo_app mocaptopo_png)

add_executable(mocaptopo main.cc)
target_link_libraries(mocaptopo PRIVATE mocaptopo_app mocaptopo_warnings)
