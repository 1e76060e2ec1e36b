# auf_robot: the simulated world and the robot (map discovery, inflation, segmentation, grid
# layout, coverage paths, motion and energy; later issues add them stage by stage).
add_library(auf_robot
  src/coverage/coverage_planner.cpp
  src/grid_layout/grid_layout.cpp
  src/inflation/inflation.cpp
  src/map_discovery/discovery.cpp
  src/map_discovery/laser.cpp
  src/map_discovery/pose_graph.cpp
  src/map_discovery/scan_matcher.cpp
  src/map_discovery/wall_lines.cpp
  src/motion/motion.cpp
  src/motion/survey_execution.cpp
  src/motion/test_walk.cpp
  src/radio/radio_world.cpp
  src/radio/scanner.cpp
  src/radio/studies.cpp
  src/segmentation/evaluation.cpp
  src/segmentation/free_space.cpp
  src/segmentation/maoris.cpp
  src/world/ap_placement.cpp
  src/world/floor_generator.cpp
)
add_library(auf::robot ALIAS auf_robot)
target_include_directories(auf_robot PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(auf_robot PUBLIC auf_core PRIVATE opencv_imgproc ${PCL_LIBRARIES} CGAL::CGAL)
target_include_directories(auf_robot SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
auf_set_warnings(auf_robot)
# GCC 12 reports -Warray-bounds inside Eigen's SSE loads when PCL's ICP templates are instantiated
# (a false positive in third-party headers, GCC PR 106247 family).
set_source_files_properties(src/map_discovery/discovery.cpp PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")
