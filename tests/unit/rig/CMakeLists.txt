# The blendshape-rig readers (modules/io: glTF morph targets, OBJ sets) and its plugin.
facemap_test(test_rig_io SOURCES test_gltf_morph.cpp test_obj_set.cpp LIBRARIES FaceMap::io)
facemap_test(test_rig_plugin SOURCES test_rig_plugin.cpp LIBRARIES FaceMap::plugin)
add_dependencies(test_rig_plugin facemap_blendshape_rig)
