# Labelling and review logic without a GUI; the example pipeline's review; the HTML report.
facemap_test(test_review SOURCES test_review.cpp test_review_compare.cpp
             LIBRARIES FaceMap::review FaceMap::pipeline FaceMap::plugin FaceMap::io FaceMap::fec_io)
add_dependencies(test_review candide3 waters)
if(TARGET facemap_review_images)
  # facemap report: the CLI writes report.html, the tables and every pair image.
  facemap_test(test_review_cli SOURCES test_review_cli.cpp
               LIBRARIES FaceMap::fec_io FaceMap::render FaceMap::review FaceMap::review_images
                         FaceMap::pipeline FaceMap::plugin)
  add_dependencies(test_review_cli facemap candide3 waters)
endif()
