# Test helpers (never part of a public include tree).
add_library(auf_test_support STATIC support/test_support.cpp)
target_include_directories(auf_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(auf_test_support PUBLIC auf_core GTest::gtest)
target_compile_definitions(auf_test_support PUBLIC
  AUF_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  AUF_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data")

auf_add_test_suite(core
  SOURCES core/error_rng_test.cpp core/types_test.cpp core/map_io_test.cpp
          core/scan_logs_test.cpp core/auf_wide_csv_test.cpp core/scenario_yaml_test.cpp
          core/run_store_test.cpp core/gaussian_process_test.cpp core/abnormal_detection_test.cpp core/lost_recovery_test.cpp core/signal_recovery_test.cpp core/peer_csv_test.cpp
          core/localization_test.cpp core/dataset_formats_test.cpp core/bssid_pairing_test.cpp
          core/fingerprint_export_test.cpp
  LIBS auf_core)
auf_add_test_suite(robot SOURCES robot/floor_generator_test.cpp robot/radio_test.cpp robot/studies_test.cpp robot/inflation_free_space_test.cpp robot/segmentation_test.cpp robot/map_discovery_test.cpp robot/pose_graph_test.cpp robot/coverage_planner_test.cpp robot/motion_test.cpp robot/survey_execution_test.cpp LIBS auf_robot)
auf_add_test_suite(render
  SOURCES render/image_test.cpp render/chart_test.cpp render/image_diff_test.cpp
          render/map_view_test.cpp render/height_field_test.cpp
  LIBS auf_render)
auf_add_test_suite(render_golden SOURCES render/golden_test.cpp LIBS auf_render LABELS golden)
target_compile_definitions(auf_render_golden_tests PRIVATE
  AUF_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  AUF_GOLDEN_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/golden-out")
auf_add_test_suite(reports SOURCES reports/html_test.cpp reports/report_test.cpp reports/compare_test.cpp LIBS auf_reports)
auf_add_test_suite(gui
  SOURCES gui-headless/pipeline_test.cpp gui-headless/recover_command_test.cpp gui-headless/import_test.cpp
  LIBS auf_app
  LABELS e2e)
target_compile_definitions(auf_gui_tests PRIVATE AUF_CLI_PATH="$<TARGET_FILE:auf>")
add_dependencies(auf_gui_tests auf)

# Architecture: module include directions (STYLE.md §1).
add_test(NAME arch.module_dependencies
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/arch/check_includes.cmake)
set_tests_properties(arch.module_dependencies PROPERTIES LABELS unit)

# Benchmarks: built, never run as tests.
add_executable(auf_bench_io bench/io_bench.cpp)
target_link_libraries(auf_bench_io PRIVATE auf_core auf_robot benchmark::benchmark)
add_executable(auf_bench_segmentation bench/segmentation_bench.cpp)
target_link_libraries(auf_bench_segmentation PRIVATE auf_core auf_robot opencv_core benchmark::benchmark)
target_compile_definitions(auf_bench_segmentation PRIVATE AUF_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data")
add_executable(auf_bench_localization bench/localization_bench.cpp)
target_link_libraries(auf_bench_localization PRIVATE auf_core benchmark::benchmark)
add_executable(auf_bench_recovery bench/recovery_bench.cpp)
target_link_libraries(auf_bench_recovery PRIVATE auf_core benchmark::benchmark)

# Parser fuzz targets (tests/fuzz/README.md). Here as corpus-replay programs under ctest, so every
# build checks the corpus; with -DAUF_FUZZ=ON and clang, as libFuzzer targets (tests/fuzz/CMakeLists.txt).
set(AUF_FUZZ_TARGETS scan_log auf_wide wigle wide_rssi msft trajectory uji_lib um_dsi export_csv tables
                     ap_list ros_map scenario_yaml peer_csv)
set(index 0)
foreach(target_name IN LISTS AUF_FUZZ_TARGETS)
  math(EXPR index "${index} + 1")
  add_executable(auf_fuzz_replay_${target_name} fuzz/fuzz_targets.cpp)
  target_compile_definitions(auf_fuzz_replay_${target_name} PRIVATE AUF_FUZZ_TARGET=${index})
  target_link_libraries(auf_fuzz_replay_${target_name} PRIVATE auf_core)
  auf_set_warnings(auf_fuzz_replay_${target_name})
  add_test(NAME fuzz.corpus.${target_name}
           COMMAND auf_fuzz_replay_${target_name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target_name})
  set_tests_properties(fuzz.corpus.${target_name} PROPERTIES LABELS unit)
endforeach()
