# Installs this build into a temporary prefix, builds plugins/example-face out of tree against
# the installed headers and CMake package, and loads it with the installed `facemap`.
#   cmake -DBINARY_DIR=... -DSOURCE_DIR=... -DWORK=... -P out_of_tree_plugin.cmake
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "failed (${code}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK})
run(${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${WORK}/prefix)
foreach(file include/facemap/plugin/face_model_plugin.hpp lib/cmake/FaceMap/FaceMapConfig.cmake
             lib/cmake/FaceMap/FaceMapTargets.cmake bin/facemap)
  if(NOT EXISTS ${WORK}/prefix/${file})
    message(FATAL_ERROR "cmake --install did not install ${file}")
  endif()
endforeach()
# The installed copy of the in-tree build would win the id; this test is about the other one.
file(REMOVE ${WORK}/prefix/lib/facemap/plugins/example_face.so)

# A plugin is built with the host's compiler flags: a sanitizer build of the host, for one,
# makes Eigen allocate differently, and a face the plugin allocates is freed by the host.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/plugins/example-face -B ${WORK}/build -G Ninja
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${WORK}/prefix
    "-DCMAKE_CXX_FLAGS=${HOST_CXX_FLAGS}" "-DCMAKE_SHARED_LINKER_FLAGS=${HOST_LINKER_FLAGS}"
    "-DCMAKE_MODULE_LINKER_FLAGS=${HOST_LINKER_FLAGS}")
run(${CMAKE_COMMAND} --build ${WORK}/build)
if(NOT EXISTS ${WORK}/build/example_face.so)
  message(FATAL_ERROR "the out-of-tree build made no example_face.so")
endif()

run(${CMAKE_COMMAND} -E env FACEMAP_PLUGIN_PATH=${WORK}/build ${WORK}/prefix/bin/facemap plugins)
if(NOT out MATCHES "example-face 1.0.0 \\(face-model\\)")
  message(FATAL_ERROR "facemap plugins does not list the out-of-tree plugin:\n${out}")
endif()
if(out MATCHES "refused [^\n]*example_face")
  message(FATAL_ERROR "the out-of-tree plugin was refused:\n${out}")
endif()
run(${CMAKE_COMMAND} -E env FACEMAP_PLUGIN_PATH=${WORK}/build ${WORK}/prefix/bin/facemap info
    ${SOURCE_DIR}/plugins/example-face/pyramid.exface)
if(NOT out MATCHES "plugin example-face" OR NOT out MATCHES "vertices:   4")
  message(FATAL_ERROR "the out-of-tree plugin did not read its face:\n${out}")
endif()
message(STATUS "out-of-tree example-face built against ${WORK}/prefix and loaded")
