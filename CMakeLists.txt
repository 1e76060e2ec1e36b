cmake_minimum_required(VERSION 3.25)
# C is enabled because PCL's VTK config needs the MPI C target on Debian.
project(auf VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AUF_BUILD_TESTS "Build the GoogleTest suites and benchmarks" ON)
option(AUF_WERROR "Treat compiler warnings as errors" OFF)
option(AUF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AUF_FUZZ "Build the parsers' libFuzzer targets (clang; see tests/fuzz/README.md)" OFF)
option(AUF_NATIVE "Build the GP's kernel loops for this machine's CPU (-march=native)" ON)

# ---- Dependencies: found once, here; used as imported targets ----------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(CGAL REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree registration)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
# The GP's Cholesky factorisations and inverses go to OpenBLAS's LAPACK (dpotrf, dpotri): at the
# kernel sizes of a region (100-1000 readings) it is 4-5x faster than Eigen's own blocked code
# built for the baseline x86-64 ISA, as it picks its kernels for the CPU at run time.
set(BLA_VENDOR OpenBLAS)
find_package(LAPACK REQUIRED)
pkg_check_modules(OSMesa REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(Cairo REQUIRED IMPORTED_TARGET cairo cairo-ft cairo-svg)
pkg_check_modules(FreeType REQUIRED IMPORTED_TARGET freetype2)
find_path(LIBSVM_INCLUDE_DIR NAMES libsvm/svm.h REQUIRED)
find_library(LIBSVM_LIBRARY NAMES svm REQUIRED)
add_library(auf_libsvm INTERFACE)
target_include_directories(auf_libsvm SYSTEM INTERFACE ${LIBSVM_INCLUDE_DIR})
target_link_libraries(auf_libsvm INTERFACE ${LIBSVM_LIBRARY})
find_path(LBFGSPP_INCLUDE_DIR NAMES LBFGSB.h REQUIRED)
add_library(auf_lbfgspp INTERFACE)
target_include_directories(auf_lbfgspp SYSTEM INTERFACE ${LBFGSPP_INCLUDE_DIR})
if(AUF_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()

# Pinned font for figures: Debian's fonts-dejavu-core, so pixels do not depend on the machine.
set(AUF_FONT_FILE "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf" CACHE FILEPATH "Font for figures")

# ---- Helpers ------------------------------------------------------------------------------
function(auf_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           $<$<BOOL:${AUF_WERROR}>:-Werror>
                                           # GCC 12 false positive on "literal" + std::string&&
                                           # at -O2 (GCC PR 105651).
                                           $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
endfunction()

if(AUF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AUF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AUF_FUZZ needs clang (libFuzzer): CC=clang CXX=clang++ cmake -DAUF_FUZZ=ON ...")
  endif()
  # Everything instrumented for coverage and the sanitizers; the targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# auf_add_test_suite(<module> SOURCES ... LIBS ... [LABELS ...]): one GoogleTest executable per
# module; every TEST becomes a ctest entry with the given labels (default: unit).
function(auf_add_test_suite module)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  set(target auf_${module}_tests)
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} auf_test_support GTest::gtest_main GTest::gmock)
  auf_set_warnings(${target})
  # GTEST_SKIP shows as "Skipped" in ctest, never as a silent pass.
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "${ARG_LABELS}" SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endfunction()

# ---- Version header ---------------------------------------------------------------------
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE AUF_GIT_DESCRIBE
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT AUF_GIT_DESCRIBE)
  set(AUF_GIT_DESCRIBE "unknown")
endif()
configure_file(core/version.hpp.in ${CMAKE_BINARY_DIR}/generated/auf/core/version.hpp @ONLY)

# ---- Modules ------------------------------------------------------------------------------
add_subdirectory(core)
add_subdirectory(robot)
add_subdirectory(render)
add_subdirectory(reports)
add_subdirectory(gui-headless)
if(AUF_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(AUF_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

message(STATUS "")
message(STATUS "auf ${PROJECT_VERSION} (${AUF_GIT_DESCRIBE}) configuration")
message(STATUS "  build type       ${CMAKE_BUILD_TYPE}")
message(STATUS "  compiler         ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
message(STATUS "  tests            ${AUF_BUILD_TESTS}   -Werror ${AUF_WERROR}   sanitizers ${AUF_SANITIZE}")
message(STATUS "  Eigen ${Eigen3_VERSION}  OpenCV ${OpenCV_VERSION}  PCL ${PCL_VERSION}  CGAL ${CGAL_VERSION}")
message(STATUS "  yaml-cpp ${yaml-cpp_VERSION}  nlohmann_json ${nlohmann_json_VERSION}  spdlog ${spdlog_VERSION}  CLI11 ${CLI11_VERSION}")
message(STATUS "  SQLite ${SQLite3_VERSION}  OSMesa ${OSMesa_VERSION}  cairo ${Cairo_cairo_VERSION}  FreeType ${FreeType_VERSION}")
message(STATUS "  libsvm ${LIBSVM_LIBRARY}  LBFGSpp ${LBFGSPP_INCLUDE_DIR}")
message(STATUS "  font             ${AUF_FONT_FILE}")
message(STATUS "")
