# libFuzzer targets, one per parser (fuzz_targets.cpp). Configure a separate build with clang:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DAUF_FUZZ=ON -DAUF_BUILD_TESTS=OFF
#   cmake --build build-fuzz --target auf_fuzz_all
set(AUF_FUZZ_TARGETS scan_log auf_wide wigle wide_rssi msft trajectory uji_lib um_dsi export_csv tables
                     ap_list ros_map scenario_yaml peer_csv)
add_custom_target(auf_fuzz_all)
set(index 0)
foreach(target_name IN LISTS AUF_FUZZ_TARGETS)
  math(EXPR index "${index} + 1")
  add_executable(auf_fuzz_${target_name} fuzz_targets.cpp)
  target_compile_definitions(auf_fuzz_${target_name} PRIVATE AUF_FUZZ_TARGET=${index} AUF_LIBFUZZER=1)
  target_link_libraries(auf_fuzz_${target_name} PRIVATE auf_core)
  target_link_options(auf_fuzz_${target_name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(auf_fuzz_all auf_fuzz_${target_name})
endforeach()
