# auf_reports: self-contained HTML/PNG reports arranging render outputs and core metrics.
add_library(auf_reports
  src/compare.cpp
  src/html.cpp
  src/initialization_figures.cpp
  src/import_figures.cpp
  src/recovery_figures.cpp
  src/localization_figures.cpp
  src/radio_figures.cpp
  src/image_diff_report.cpp
  src/report.cpp
)
add_library(auf::reports ALIAS auf_reports)
target_include_directories(auf_reports PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(auf_reports PUBLIC auf_core auf_render)
auf_set_warnings(auf_reports)
