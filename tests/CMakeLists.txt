include(GoogleTest)

# Tests that read ../shared find it through MOCAP_SHARED (default: ../shared beside the project)
# and skip with a message where it is absent.
get_filename_component(MOCAPTOPO_DEFAULT_SHARED "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

function(mocaptopo_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock mocaptopo_warnings)
  target_compile_definitions(${name} PRIVATE
    MOCAPTOPO_DEFAULT_SHARED="${MOCAPTOPO_DEFAULT_SHARED}"
    MOCAPTOPO_CLI="$<TARGET_FILE:mocaptopo>"
    MOCAPTOPO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

mocaptopo_test(libtopo_tests
  libtopo/spm_test.cc
  libtopo/known_motion_test.cc
  libtopo/edge_alternatives_test.cc
  libtopo/scaled_twist_test.cc
  libtopo/relative_motion_test.cc
  libtopo/motion_entropy_test.cc
  libtopo/mutual_information_test.cc
  libtopo/spanning_tree_test.cc
  libtopo/spm_fit_test.cc
  libtopo/rigid_fit_test.cc
  libtopo/rigid_groups_test.cc
  libtopo/skeleton_motion_test.cc
  libtopo/tree_normal_equations_test.cc
  libtopo/joint_centre_test.cc
  libtopo/kernel_density_test.cc
  libtopo/kernel_rows_test.cc
  libtopo/motion_arrays_test.cc
  libtopo/order_statistics_test.cc
  libtopo/rigid_mutual_information_test.cc
  libtopo/synthetic_topology_test.cc
)
# Ceres: spm_fit_test's oracle for the SPM fit's own reweighted steps.
target_link_libraries(libtopo_tests PRIVATE libtopo Ceres::ceres)
# kernel_rows_test, motion_arrays_test, order_statistics_test and kernel_density_test reach the private loops and draws the MI is built on.
target_include_directories(libtopo_tests PRIVATE ${PROJECT_SOURCE_DIR}/libtopo/src)

mocaptopo_test(mocap_io_tests
  mocap_io/assimp_bridge_test.cc
  mocap_io/atomic_file_test.cc
  mocap_io/bvh_test.cc
  mocap_io/c3d_reference_test.cc
  mocap_io/c3d_test.cc
  mocap_io/c3d_writer_test.cc
  mocap_io/decimal_test.cc
  mocap_io/file_bytes_test.cc
  mocap_io/marker_recording_test.cc
  mocap_io/points2d_test.cc
  mocap_io/recording_file_test.cc
  mocap_io/segment_map_test.cc
  mocap_io/trc_test.cc
)
target_link_libraries(mocap_io_tests PRIVATE mocap_io mocap_io_assimp nlohmann_json::nlohmann_json assimp::assimp)
# file_bytes_test reaches the private FileBytes the readers parse from.
target_include_directories(mocap_io_tests PRIVATE ${PROJECT_SOURCE_DIR}/mocap_io/src)

find_package(PkgConfig REQUIRED)
pkg_check_modules(FIGURE_CHECKS REQUIRED IMPORTED_TARGET tinyxml2 cairo)
mocaptopo_test(app_tests app/batch_shards_test.cc app/figures_test.cc app/progress_log_test.cc app/session_solve_test.cc app/skeleton_recovery_test.cc
  pipeline/segments_from_motion_test.cc
  app/module_symbol_test.cc app/synthetic_humanoid_test.cc)
target_link_libraries(app_tests PRIVATE mocaptopo_app mocaptopo_modules PkgConfig::FIGURE_CHECKS)
target_compile_definitions(app_tests PRIVATE MOCAPTOPO_COMMANDS_MODULE="$<TARGET_FILE:mocaptopo_commands>")
add_dependencies(app_tests mocaptopo_commands)

# Its own binary: it replaces the global operator new to count the heap allocations of the solve's
# stages, which no other test should pay for.
mocaptopo_test(allocation_tests app/inner_loop_allocations_test.cc)
target_link_libraries(allocation_tests PRIVATE mocaptopo_app)

mocaptopo_test(cli_tests app/batch_test.cc app/cli_test.cc app/gltf_clients_test.cc app/segments_cli_test.cc
  app/slurm_test.cc)
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE MOCAPTOPO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_tests mocaptopo)
