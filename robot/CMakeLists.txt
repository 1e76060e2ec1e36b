# auf_robot: the simulated world and the robot (map discovery, inflation, segmentation, grid
# layout, coverage paths, motion and energy; later issues add them stage by stage).
add_library(auf_robot
  src/inflation/inflation.cpp
  src/radio/radio_world.cpp
  src/radio/scanner.cpp
  src/radio/studies.cpp
  src/segmentation/free_space.cpp
  src/world/ap_placement.cpp
  src/world/floor_generator.cpp
)
add_library(auf::robot ALIAS auf_robot)
target_include_directories(auf_robot PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(auf_robot PUBLIC auf_core PRIVATE opencv_imgproc)
auf_set_warnings(auf_robot)
