# libFuzzer targets, one a reader. Configure with clang and
#   -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined,fuzzer-no-link"
# (scripts/fuzz.sh does it all).
foreach(reader c3d trc bvh)
  add_executable(fuzz_${reader} fuzz_${reader}.cc)
  target_link_libraries(fuzz_${reader} PRIVATE mocap_io mocaptopo_warnings)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
endforeach()
