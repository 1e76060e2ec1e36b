# The composition root: pipeline jobs (auf_app) and the `auf` executable.
add_library(auf_app
  src/image_diff_command.cpp
  src/pipeline.cpp
  src/recover_command.cpp
  src/recovery_stage.cpp
  src/localization_stage.cpp
  src/real_data_stage.cpp
  src/import_command.cpp
  src/export_command.cpp
  src/authors_command.cpp
  src/segment_command.cpp
)
target_include_directories(auf_app PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(auf_app PUBLIC auf_core auf_robot auf_render auf_reports)
auf_set_warnings(auf_app)

add_executable(auf
  src/main.cpp
  src/progress_bar.cpp
)
target_link_libraries(auf PRIVATE auf_app CLI11::CLI11)
auf_set_warnings(auf)
