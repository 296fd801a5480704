# Command-line tests: run build/bin/facemap and check exit codes (0 ok, 1 failure, 2 usage)
# and, where given, a text its output must contain.
#   facemap_cli_test(name EXIT code [OUTPUT text] ARGS arg...)
function(facemap_cli_test name)
  cmake_parse_arguments(ARG "" "EXIT;OUTPUT" "ARGS" ${ARGN})
  list(JOIN ARG_ARGS "|" joined)
  add_test(NAME cli.${name}
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:facemap>|${joined}"
            -DEXPECTED_EXIT=${ARG_EXIT} "-DEXPECTED_OUTPUT=${ARG_OUTPUT}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli")
endfunction()

# CANDIDE-3 (plugins/candide3)
facemap_cli_test(candide3_info EXIT 0 OUTPUT "vertices:   113" ARGS info candide3)
facemap_cli_test(candide3_info_json EXIT 0 OUTPUT "\"vertices\": 113" ARGS info candide3 --json)
facemap_cli_test(candide3_extract_auvs EXIT 0 OUTPUT "wrote 44 expressions of candide3"
  ARGS extract candide3 -o ${CMAKE_CURRENT_BINARY_DIR}/candide3-auv.json --params "AUV*")
facemap_cli_test(candide3_malformed_wfm EXIT 1 OUTPUT "bad-number.wfm:6: 'one' is not a number"
  ARGS info ${FACEMAP_TEST_DATA}/wfm/bad-number.wfm)
facemap_cli_test(candide3_unknown_face EXIT 1 OUTPUT "candide3" ARGS info no-such-face)
facemap_cli_test(info_without_face EXIT 2 ARGS info)
facemap_cli_test(info_unknown_option EXIT 2 ARGS info candide3 --no-such-option)

# facemap run: the shipped example pipeline end to end (load, label, extract, static analysis,
# PSO, dynamic analysis, review, export), and a broken project file.
facemap_cli_test(run_example_candide3_to_waters EXIT 0 OUTPUT "pipeline finished: 11 nodes, 0 failed"
  ARGS run ${FACEMAP_RESOURCES}/pipelines/candide3-to-waters.fmproj -q
       -o ${CMAKE_CURRENT_BINARY_DIR}/run-example)
facemap_cli_test(run_example_candide3_to_arkit52 EXIT 0 OUTPUT "pipeline finished: 11 nodes, 0 failed"
  ARGS run ${FACEMAP_RESOURCES}/pipelines/candide3-to-arkit52.fmproj -q
       -o ${CMAKE_CURRENT_BINARY_DIR}/run-example-arkit)
set_tests_properties(cli.run_example_candide3_to_arkit52 PROPERTIES COST 30)  # long: start early
facemap_cli_test(run_unknown_node_kind EXIT 1 OUTPUT "unknown-kind.fmproj (field /nodes/0/kind)"
  ARGS run ${FACEMAP_TEST_DATA}/pipelines/unknown-kind.fmproj)

# facemap map: the literal reading of A_added (README "Two readings of A_added") reaches one
# more distinct jaw target than the default; an unknown reading is a usage error.
facemap_cli_test(map_added_movement_literal EXIT 0 OUTPUT "unique mappings: 7 of 20"
  ARGS map candide3 waters --region jaw --added-movement literal)
facemap_cli_test(map_added_movement_default EXIT 0 OUTPUT "unique mappings: 6 of 20"
  ARGS map candide3 waters --region jaw)
facemap_cli_test(map_added_movement_unknown EXIT 2 OUTPUT "--added-movement"
  ARGS map candide3 waters --region jaw --added-movement sideways)
