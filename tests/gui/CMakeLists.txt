# GUI tests (QtTest). They need a display; CI runs them under
#   xvfb-run -a -s "-screen 0 1280x800x24" ctest -L gui
# facemap_gui_test(name SOURCES ... LIBRARIES ...)
function(facemap_gui_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} Qt6::Test facemap_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE
    FACEMAP_TEST_DATA="${FACEMAP_TEST_DATA}" FACEMAP_RESOURCES="${FACEMAP_RESOURCES}"
    FACEMAP_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES AUTOMOC ON
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS gui TIMEOUT 180)
endfunction()

# The studio shell: node editor, properties, plot, main window, the studio executable.
facemap_gui_test(test_gui_node_editor SOURCES test_node_editor.cpp toy_kinds.hpp
                 LIBRARIES FaceMap::ui)
facemap_gui_test(test_gui_fitness_plot SOURCES test_fitness_plot.cpp
                 LIBRARIES FaceMap::ui QCustomPlotQt6::QCustomPlotQt6)
target_compile_definitions(test_gui_fitness_plot PRIVATE QCUSTOMPLOT_USE_LIBRARY)
facemap_gui_test(test_gui_main_window SOURCES test_main_window.cpp toy_kinds.hpp
                 LIBRARIES FaceMap::ui FaceMap::io)
facemap_gui_test(test_gui_studio SOURCES test_studio.cpp LIBRARIES FaceMap::io Qt6::Gui)
add_dependencies(test_gui_studio facemap-studio candide3)
foreach(plugin waters facemap_blendshape_rig)
  if(TARGET ${plugin})
    add_dependencies(test_gui_studio ${plugin})
  endif()
endforeach()
# Both shipped examples run to the end in it (the ARKit one loads a 5,000-vertex head).
set_tests_properties(test_gui_studio PROPERTIES TIMEOUT 600)
target_compile_definitions(test_gui_studio PRIVATE
  FACEMAP_STUDIO="$<TARGET_FILE:facemap-studio>")

# The Qt 6 <-> VTK viewport bridge; once more at device pixel ratio 2.
facemap_gui_test(test_gui_face_viewport SOURCES test_face_viewport.cpp
                 LIBRARIES FaceMap::ui FaceMap::render FaceMap::io)
add_test(NAME test_gui_face_viewport_hidpi COMMAND test_gui_face_viewport)
set_tests_properties(test_gui_face_viewport_hidpi PROPERTIES LABELS gui TIMEOUT 180
                     ENVIRONMENT QT_SCALE_FACTOR=2)

# The shipped examples with the real faces: run to a review, sliders, framing, coalescing.
facemap_gui_test(test_gui_examples SOURCES test_examples.cpp
                 LIBRARIES FaceMap::ui FaceMap::render FaceMap::plugin FaceMap::fec)
foreach(plugin candide3 waters facemap_blendshape_rig)
  if(TARGET ${plugin})
    add_dependencies(test_gui_examples ${plugin})
  endif()
endforeach()

# Labelling and review: clicks, box and brush on known geometry, labels round trip, the
# example run's review grid and an override through save and reload.
facemap_gui_test(test_gui_labelling_review SOURCES test_labelling_review.cpp
                 LIBRARIES FaceMap::ui FaceMap::review FaceMap::plugin FaceMap::io FaceMap::fec_io)
add_dependencies(test_gui_labelling_review candide3 waters)

# Robot faces in the studio (issue 7): driver drop-down, Record, playback, time-outs.
facemap_gui_test(test_gui_robot_panel SOURCES test_robot_panel.cpp
                 LIBRARIES FaceMap::ui FaceMap::render FaceMap::plugin)
add_dependencies(test_gui_robot_panel sim_robot serial_servo candide3)

# Two runs' pair grids side by side; labelling without a run; the brush circle; a narrow dock.
facemap_gui_test(test_gui_review_compare SOURCES test_review_compare.cpp
                 LIBRARIES FaceMap::ui FaceMap::review FaceMap::plugin FaceMap::io FaceMap::fec_io)
add_dependencies(test_gui_review_compare candide3 waters)
