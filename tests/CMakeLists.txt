# Unit tests per module (GoogleTest, no display), GUI tests (QtTest under xvfb-run),
# benchmarks (Google Benchmark). Test data: tests/data and the shipped resources.
set(FACEMAP_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(FACEMAP_RESOURCES ${CMAKE_SOURCE_DIR}/resources)

# facemap_test(name SOURCES ... LIBRARIES ... [LABELS ...])
function(facemap_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gtest_main facemap_warnings)
  # Compiled as the shared precompiled header was (cmake/FaceMapPch.cmake).
  target_compile_options(${name} PRIVATE $<$<BOOL:${FACEMAP_PCH}>:-fPIC>)
  facemap_use_pch(${name} test)
  target_compile_definitions(${name} PRIVATE
    FACEMAP_TEST_DATA="${FACEMAP_TEST_DATA}" FACEMAP_RESOURCES="${FACEMAP_RESOURCES}"
    FACEMAP_BINARY_DIR="${CMAKE_BINARY_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit;${ARG_LABELS}")
endfunction()

file(GLOB unit_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(dir ${unit_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
if(FACEMAP_BUILD_GUI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt)
  add_subdirectory(gui)
endif()
if(FACEMAP_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
