# PNG charts of the experiments (QCustomPlot, offscreen). GUI builds only; the interface has
# no Qt, so the CLI uses it without Qt headers.
facemap_library(facemap_report
  SOURCES src/plots.cpp
  PUBLIC FaceMap::core
  PRIVATE Qt6::Widgets Qt6::PrintSupport QCustomPlotQt6::QCustomPlotQt6)
target_compile_definitions(facemap_report PRIVATE QCUSTOMPLOT_USE_LIBRARY)
add_library(FaceMap::report ALIAS facemap_report)
