# mocap_io: motion-capture files in and out. Knows nothing of topology.
add_library(mocap_io
  src/atomic_file.cc
  src/c3d.cc
  src/io_error.cc
  src/points2d.cc
  src/units.cc
)
target_include_directories(mocap_io PUBLIC include)
target_link_libraries(mocap_io PRIVATE mocaptopo_warnings)
