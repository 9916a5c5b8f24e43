graspscope_add_library(overlays
  src/colormap.cpp
  src/depth_figure.cpp
  src/cairo_image.cpp
  src/png_file.cpp
  src/grasp_glyph.cpp
  src/figure_parts.cpp
  src/scale_bar.cpp
  src/sampling_figure.cpp
  src/crop_montage.cpp
  src/canvas.cpp
  src/figure_size.cpp
  src/ticks.cpp
  src/histogram_bins.cpp
  src/axes.cpp
  src/stack_vertically.cpp
  src/colorbar.cpp
  src/label_figures.cpp
  src/confusion_figure.cpp
  src/quality_figure.cpp
  src/cem_figure.cpp
  src/grasp_function_figure.cpp
  src/png_encoder.cpp
  src/run_deflate.cpp)
target_link_libraries(graspscope_overlays
  PUBLIC graspscope::sessions opencv_core
  PRIVATE PkgConfig::CAIRO PkgConfig::LIBDEFLATE)
