# Face data model: meshes, parameters, deformers, expressions, regions. Eigen only, no Qt.
facemap_library(facemap_core
  SOURCES src/error.cpp src/mesh.cpp src/deformer.cpp src/waters_muscle.cpp
          src/face_model.cpp src/expression.cpp src/region.cpp
  PUBLIC Eigen3::Eigen)
add_library(FaceMap::core ALIAS facemap_core)
