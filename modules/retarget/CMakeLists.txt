# Retargeting animations with a trained mapping: the retargeter, clips (CSV, glTF), temporal
# measures, blended and switch-penalised selection. No Qt.
facemap_library(facemap_retarget
  SOURCES src/retargeter.cpp src/clip_csv.cpp src/clip_gltf.cpp src/temporal.cpp src/nnls.cpp src/selection.cpp
  PUBLIC FaceMap::fec_io FaceMap::io
  PRIVATE assimp::assimp)
add_library(FaceMap::retarget ALIAS facemap_retarget)
