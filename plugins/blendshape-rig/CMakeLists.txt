# blendshape-rig: faces as blendshape rigs, glTF 2.0 morph targets (assimp) and OBJ sets
# (OpenMesh); the readers live in modules/io.
facemap_plugin(facemap_blendshape_rig
  SOURCES blendshape_rig_plugin.cpp blendshape_rig_plugin.hpp info.json
  LIBRARIES FaceMap::io)
