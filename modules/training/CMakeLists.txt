# PSO training (ALGORITHM.md §7): objectives, original and constrained PSO, independent
# swarms evaluated in parallel (oneTBB), checkpoints, test functions, the mapping objective.
# No Qt.
facemap_library(facemap_training
  SOURCES src/random.cpp src/pso.cpp src/checkpoint.cpp src/test_functions.cpp
          src/mapping_objective.cpp
  PUBLIC FaceMap::core FaceMap::io FaceMap::fec
  PRIVATE TBB::tbb)
add_library(FaceMap::training ALIAS facemap_training)
