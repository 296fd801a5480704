# File formats: the project's JSON documents, WFM, Waters .dat, OBJ/PLY (OpenMesh),
# glTF/FBX morph targets (assimp), CSV. No Qt.
facemap_library(facemap_io
  SOURCES src/files.cpp src/json_document.cpp src/documents.cpp src/wfm.cpp
  PUBLIC FaceMap::core nlohmann_json::nlohmann_json)
add_library(FaceMap::io ALIAS facemap_io)
target_sources(facemap_io PRIVATE src/waters.cpp)
# glTF morph targets (assimp) and OBJ sets (OpenMesh): the blendshape-rig plugin's formats.
target_sources(facemap_io PRIVATE src/gltf_morph.cpp src/obj_set.cpp src/openmesh_obj.cpp)
target_link_libraries(facemap_io PRIVATE assimp::assimp OpenMeshCore)
