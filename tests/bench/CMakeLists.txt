# Speed is measured here, never in unit tests. Run: build/bin/mocaptopo_bench
get_filename_component(MOCAPTOPO_DEFAULT_SHARED "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
add_executable(mocaptopo_bench batch_bench.cc io_bench.cc mi_matrix_bench.cc skeleton_bench.cc)
target_link_libraries(mocaptopo_bench PRIVATE libtopo mocap_io mocaptopo_app benchmark::benchmark_main mocaptopo_warnings)
target_compile_definitions(mocaptopo_bench PRIVATE MOCAPTOPO_DEFAULT_SHARED="${MOCAPTOPO_DEFAULT_SHARED}")
