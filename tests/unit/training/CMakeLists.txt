facemap_test(test_training_pso SOURCES test_pso.cpp test_checkpoint.cpp
  LIBRARIES FaceMap::training)

# Over the real faces, loaded through the shipped plugins.
facemap_test(test_training_mapping SOURCES test_mapping_objective.cpp
  LIBRARIES FaceMap::training FaceMap::plugin)
foreach(plugin candide3 waters)
  if(TARGET ${plugin})
    add_dependencies(test_training_mapping ${plugin})
  endif()
endforeach()

# `facemap train` end to end: SIGKILL and resume, thread counts, continuing a finished run.
foreach(mode kill-resume threads continue interrupt)
  add_test(NAME cli_train_${mode}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/train_kill_resume.sh $<TARGET_FILE:facemap>
            ${CMAKE_CURRENT_BINARY_DIR}/cli-train-${mode} ${mode})
  set_tests_properties(cli_train_${mode} PROPERTIES LABELS "cli" TIMEOUT 300)
endforeach()

# `facemap experiment NAME --quick`: files, columns and (GUI builds) charts.
if(TARGET FaceMap::report)
  set(with_plots 1)
else()
  set(with_plots 0)
endif()
foreach(name eq16 table5 fig30 fig31 fig26 table6)
  add_test(NAME cli_experiment_${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/experiment_quick.sh $<TARGET_FILE:facemap>
            ${CMAKE_CURRENT_BINARY_DIR}/cli-experiment-${name} ${name} ${with_plots})
  set_tests_properties(cli_experiment_${name} PROPERTIES LABELS "cli" TIMEOUT 600)
endforeach()
