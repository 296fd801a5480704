# Every FaceMap target builds warnings-clean with -Wall -Wextra.
add_library(facemap_warnings INTERFACE)
target_compile_options(facemap_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local
  $<$<BOOL:${FACEMAP_WARNINGS_AS_ERRORS}>:-Werror>)
add_library(FaceMap::warnings ALIAS facemap_warnings)

# Helper: a FaceMap library target with the usual settings; NO_PCH: without the precompiled
# header (cmake/FaceMapPch.cmake), for sources compiled with other code-generation flags.
function(facemap_library name)
  cmake_parse_arguments(ARG "NO_PCH" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  if(NOT ARG_NO_PCH)
    facemap_use_pch(${name} engine)
  endif()
  # Installed headers live in <prefix>/include (cmake/FaceMapInstall.cmake).
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:include>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE} facemap_warnings)
  install(TARGETS ${name} LIBRARY DESTINATION lib)
endfunction()
