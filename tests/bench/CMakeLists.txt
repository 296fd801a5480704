# Google Benchmark programs (run them from the build folder; see README "Performance").
add_executable(bench_fec bench_fec.cpp)
target_link_libraries(bench_fec PRIVATE FaceMap::fec FaceMap::plugin benchmark::benchmark
                      facemap_warnings)
set_target_properties(bench_fec PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
foreach(plugin candide3 waters)
  if(TARGET ${plugin})
    add_dependencies(bench_fec ${plugin})
  endif()
endforeach()

# Mapping runs per second during PSO training, 1 and 2 threads (issue 4).
add_executable(bench_training bench_training.cpp)
target_link_libraries(bench_training PRIVATE FaceMap::training FaceMap::plugin
                      benchmark::benchmark facemap_warnings)
set_target_properties(bench_training PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
foreach(plugin candide3 waters)
  if(TARGET ${plugin})
    add_dependencies(bench_training ${plugin})
  endif()
endforeach()

# One parameter-slider update in the studio: deform, then the scene's new positions (issue 5).
if(TARGET FaceMap::render)
  add_executable(bench_viewport bench_viewport.cpp)
  target_link_libraries(bench_viewport PRIVATE FaceMap::render FaceMap::plugin
                        benchmark::benchmark facemap_warnings)
  set_target_properties(bench_viewport PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  foreach(plugin candide3 waters facemap_blendshape_rig)
    if(TARGET ${plugin})
      add_dependencies(bench_viewport ${plugin})
    endif()
  endforeach()
endif()
