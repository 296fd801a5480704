# Labelling and review logic with no Qt: region edits, picking maths, the review's view of a
# mapping (pairs, failures, per-vertex error, overrides, two runs side by side) and the HTML
# report. The studio's widgets and `facemap report` sit on top of it.
facemap_library(facemap_review
  SOURCES src/region_editing.cpp src/review_data.cpp src/html_report.cpp
  PUBLIC FaceMap::core FaceMap::fec FaceMap::pipeline
  PRIVATE FaceMap::io FaceMap::fec_io)
add_library(FaceMap::review ALIAS facemap_review)

# The report's pictures (VTK renders of the pairs, QCustomPlot charts): GUI builds only.
if(TARGET FaceMap::render AND TARGET FaceMap::report)
  facemap_library(facemap_review_images
    SOURCES src/report_images.cpp
    PUBLIC FaceMap::review
    PRIVATE FaceMap::render FaceMap::report FaceMap::io FaceMap::fec_io)
  add_library(FaceMap::review_images ALIAS facemap_review_images)
endif()
