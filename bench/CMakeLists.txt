# Speed is measured here, never in unit tests. Run: build/bin/mocaptopo_bench
add_executable(mocaptopo_bench mi_matrix_bench.cc)
target_link_libraries(mocaptopo_bench PRIVATE libtopo benchmark::benchmark mocaptopo_warnings)
