# One folder per plugin; each ships its own info.json.
foreach(plugin candide3 waters blendshape-rig sim-robot serial-servo example-face)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${plugin}/CMakeLists.txt)
    add_subdirectory(${plugin})
  endif()
endforeach()
