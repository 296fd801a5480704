if(TARGET FaceMap::report)
  facemap_test(test_report_plots SOURCES test_plots.cpp LIBRARIES FaceMap::report Qt6::Gui)
endif()
