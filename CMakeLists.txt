cmake_minimum_required(VERSION 3.25)
project(FaceMapStudio VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Facial expression cloning with fuzzy membership functions")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Rebuilds after a branch switch or in a second build folder reuse earlier compiles.
find_program(FACEMAP_CCACHE ccache)
if(FACEMAP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  if(FACEMAP_PCH)  # ccache caches compilations that use a precompiled header only when told to
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
        CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
        ${FACEMAP_CCACHE})
  else()
    set(CMAKE_CXX_COMPILER_LAUNCHER ${FACEMAP_CCACHE})
  endif()
endif()

# Build-tree layout mirrors the installed one, so the executables find plugins and
# resources relative to themselves: bin/, lib/facemap/plugins/, share/facemap/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
# The engine libraries are shared so that plugins (in-tree and out-of-tree) link the same
# copy the executables use; executables find them through a relative RPATH.
set(BUILD_SHARED_LIBS ON)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../lib")
set(FACEMAP_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/facemap/plugins)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share)
if(NOT EXISTS ${CMAKE_BINARY_DIR}/share/facemap)
  file(CREATE_LINK ${CMAKE_SOURCE_DIR}/resources ${CMAKE_BINARY_DIR}/share/facemap SYMBOLIC)
endif()

option(FACEMAP_BUILD_GUI "Build the Qt 6 studio and the VTK renderer" ON)
option(FACEMAP_BUILD_TESTS "Build unit, GUI and fuzz-free tests" ON)
option(FACEMAP_BUILD_BENCH "Build Google Benchmark programs" ON)
option(FACEMAP_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

include(cmake/FaceMapWarnings.cmake)
include(cmake/FaceMapDependencies.cmake)
include(cmake/FaceMapPch.cmake)

if(FACEMAP_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(modules)
add_subdirectory(plugins)
add_subdirectory(app)
if(FACEMAP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
include(cmake/FaceMapInstall.cmake)
include(packaging/CPackConfig.cmake)
