# libtopo: poses, twists, mutual information, spanning trees. Knows nothing of files.
add_library(libtopo
  src/motion_entropy.cc
  src/joint_centre.cc
  src/kernel_rows.cc
  src/edge_alternatives.cc
  src/known_motion.cc
  src/motion_arrays.cc
  src/mutual_information.cc
  src/recovered_skeleton.cc
  src/relative_motion.cc
  src/rigid_fit.cc
  src/rigid_groups.cc
  src/rigid_mutual_information.cc
  src/scaled_twist.cc
  src/skeleton_motion.cc
  src/spanning_tree.cc
  src/spm.cc
  src/spm_fit.cc
  src/synthetic_body.cc
  src/topology.cc
  src/tree_normal_equations.cc
)
set_target_properties(libtopo PROPERTIES OUTPUT_NAME topo)
# The kernel loops vectorise only when their selects need not keep floating-point traps and their
# square roots need not set errno (nothing here reads it).
set_source_files_properties(src/kernel_rows.cc src/motion_arrays.cc PROPERTIES COMPILE_OPTIONS
                            "-fno-trapping-math;-fno-math-errno")
target_include_directories(libtopo PUBLIC include)
target_link_libraries(libtopo
  PUBLIC Eigen3::Eigen
  PRIVATE Boost::headers OpenMP::OpenMP_CXX mocaptopo_warnings)
