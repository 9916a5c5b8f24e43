graspscope_add_library(overlays
  src/colormap.cpp
  src/depth_figure.cpp)
target_link_libraries(graspscope_overlays
  PUBLIC graspscope::core opencv_core
  PRIVATE PkgConfig::CAIRO)
