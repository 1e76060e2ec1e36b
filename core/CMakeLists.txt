# auf_core_types: value types every module may use (Eigen only).
add_library(auf_core_types
  src/types/access_point.cpp
  src/types/occupancy_grid.cpp
  src/types/scan_survey.cpp
  src/error.cpp
  src/rng.cpp
)
add_library(auf::core_types ALIAS auf_core_types)
target_include_directories(auf_core_types PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
target_link_libraries(auf_core_types PUBLIC Eigen3::Eigen)
auf_set_warnings(auf_core_types)

# auf_core: survey processing, I/O, run store (later: recovery, GP maps, localization).
add_library(auf_core
  src/gp/gaussian_process.cpp
  src/gp/kernel_loops.cpp
  src/gp/wall_crossings.cpp
  src/gp/lapack.cpp
  src/localization/fingerprint_localizer.cpp
  src/localization/particle_filter.cpp
  src/recovery/abnormal_detection.cpp
  src/recovery/svr.cpp
  src/recovery/lost_recovery.cpp
  src/recovery/signal_recovery.cpp
  src/intake/bssid_pairing.cpp
  src/intake/scan_cleaning.cpp
  src/io/atomic_file.cpp
  src/io/dataset_formats.cpp
  src/io/fingerprint_export.cpp
  src/io/import_diagnostics.cpp
  src/io/coverage_path_json.cpp
  src/io/map_io.cpp
  src/io/peer_csv.cpp
  src/io/radio_study_json.cpp
  src/io/raster_image_io.cpp
  src/io/scan_logs.cpp
  src/io/scenario_yaml.cpp
  src/io/text_table.cpp
  src/io/yaml_fields.cpp
  src/logging.cpp
  src/process.cpp
  src/scenario.cpp
  src/statistics.cpp
  src/store/metrics.cpp
  src/store/run_store.cpp
)
add_library(auf::core ALIAS auf_core)
target_include_directories(auf_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(auf_core
  PUBLIC auf_core_types nlohmann_json::nlohmann_json spdlog::spdlog
  PRIVATE yaml-cpp SQLite::SQLite3 OpenSSL::Crypto opencv_core opencv_imgcodecs
          auf_libsvm auf_lbfgspp Threads::Threads LAPACK::LAPACK)
auf_set_warnings(auf_core)
if(AUF_NATIVE)
  # The GP's exp loops for this machine's vector unit (see src/gp/kernel_loops.hpp: only plain
  # arrays cross into this file, so its Eigen alignment never meets the baseline build's).
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native AUF_COMPILER_HAS_MARCH_NATIVE)
  if(AUF_COMPILER_HAS_MARCH_NATIVE)
    # GCC 12 warns inside its own avx512fintrin.h on Eigen's AVX-512 packets (the _mm512_undefined
    # operands of the masked intrinsics; GCC PR 105593): a false positive, off for this file.
    set_source_files_properties(src/gp/kernel_loops.cpp PROPERTIES COMPILE_OPTIONS
                                "-march=native;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized;-Wno-uninitialized>")
  endif()
endif()
