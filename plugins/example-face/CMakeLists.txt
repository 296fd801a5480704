# example-face: the template for plugin authors. It builds in two ways with this one file:
#  - in the FaceMap source tree (plugins/CMakeLists.txt adds it), and
#  - out of tree, against an installed FaceMap:
#      cmake -S plugins/example-face -B build-example -DCMAKE_PREFIX_PATH=/usr/local
#      cmake --build build-example
#      FACEMAP_PLUGIN_PATH=$PWD/build-example facemap plugins
cmake_minimum_required(VERSION 3.25)
project(facemap_example_face LANGUAGES CXX)

if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  # FaceMap::plugin and friends, and facemap_plugin() (FaceMapPlugin.cmake).
  find_package(FaceMap 0.1 REQUIRED)
endif()

# A MODULE library with the plugin's info.json built in; Qt's moc runs on it.
facemap_plugin(example_face
  SOURCES example_face_plugin.hpp example_face_plugin.cpp info.json)
