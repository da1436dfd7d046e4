# The mocaptopo command line: parses options, wires mocap_io to libtopo, owns logging.
add_executable(mocaptopo
  main.cc
  eval_command.cc
  info_command.cc
  segment_points.cc
  synth_command.cc
  topology_command.cc
  topology_json.cc
)
target_link_libraries(mocaptopo PRIVATE libtopo mocap_io CLI11::CLI11 nlohmann_json::nlohmann_json
                      spdlog::spdlog mocaptopo_warnings)
