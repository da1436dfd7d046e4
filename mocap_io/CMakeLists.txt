# mocap_io: motion-capture files in and out. Knows nothing of topology.
add_library(mocap_io
  src/atomic_file.cc
  src/bvh.cc
  src/c3d.cc
  src/c3d_writer.cc
  src/io_error.cc
  src/marker_recording.cc
  src/points2d.cc
  src/segment_map.cc
  src/recording_file.cc
  src/skeleton.cc
  src/file_bytes.cc
  src/trc.cc
  src/units.cc
)
target_include_directories(mocap_io PUBLIC include)
target_link_libraries(mocap_io PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json mocaptopo_warnings)

# The assimp bridge (glTF, FBX ...) apart: a program that reads only our own formats does not load
# assimp and its libraries, which were a third of `info`'s start-up (issue #14).
add_library(mocap_io_assimp src/assimp_bridge.cc)
target_link_libraries(mocap_io_assimp PUBLIC mocap_io PRIVATE assimp::assimp mocaptopo_warnings)
