# pipeline: the main job as library calls (recordings and a segment map in, a skeleton out), on
# libtopo and mocap_io's types. No files read or written here, no command line.
add_library(mocaptopo_pipeline
  src/marker_topology.cc
  src/rigid_bodies.cc
  src/segment_points.cc
  src/segments_from_motion.cc
  src/two_body_test.cc
  src/skeleton_solve.cc
)
target_include_directories(mocaptopo_pipeline PUBLIC include)
target_link_libraries(mocaptopo_pipeline
  PUBLIC libtopo mocap_io
  PRIVATE OpenMP::OpenMP_CXX mocaptopo_warnings)
