graspscope_add_library(overlays
  src/colormap.cpp
  src/depth_figure.cpp
  src/cairo_image.cpp
  src/png_file.cpp)
target_link_libraries(graspscope_overlays
  PUBLIC graspscope::core opencv_core
  PRIVATE PkgConfig::CAIRO)
