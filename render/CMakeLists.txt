# auf_render: figures as images (cairo 2-D charts, OSMesa 3-D views). Depends on core types only.
add_library(auf_render
  src/canvas.cpp
  src/chart.cpp
  src/color.cpp
  src/image.cpp
  src/height_field.cpp
  src/image_diff.cpp
  src/map_view.cpp
  src/ticks.cpp
)
add_library(auf::render ALIAS auf_render)
target_include_directories(auf_render PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(auf_render PUBLIC auf_core_types PRIVATE PkgConfig::Cairo PkgConfig::FreeType PkgConfig::OSMesa)
target_compile_definitions(auf_render PRIVATE AUF_FONT_FILE="${AUF_FONT_FILE}")
auf_set_warnings(auf_render)
