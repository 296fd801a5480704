facemap_test(test_training_pso SOURCES test_pso.cpp test_checkpoint.cpp
  LIBRARIES FaceMap::training)
