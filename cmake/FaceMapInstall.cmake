# The SDK for plugins built out of tree: the headers and engine libraries a plugin needs, as
# imported targets (FaceMap::core, FaceMap::io, FaceMap::robot, FaceMap::plugin), the
# facemap_plugin() function, and FaceMapConfig.cmake so that after `cmake --install`
#   find_package(FaceMap) / facemap_plugin(my_face SOURCES ...)
# works (plugins/example-face is the template).
include(CMakePackageConfigHelpers)
set(FACEMAP_SDK_MODULES core io robot plugin)
set(FACEMAP_SDK_TARGETS)
foreach(module ${FACEMAP_SDK_MODULES})
  set_target_properties(facemap_${module} PROPERTIES EXPORT_NAME ${module})
  list(APPEND FACEMAP_SDK_TARGETS facemap_${module})
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/modules/${module}/include/ DESTINATION include)
endforeach()
install(TARGETS ${FACEMAP_SDK_TARGETS} EXPORT FaceMapTargets LIBRARY DESTINATION lib)
install(EXPORT FaceMapTargets NAMESPACE FaceMap:: DESTINATION lib/cmake/FaceMap)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/FaceMapConfig.cmake.in
  ${CMAKE_BINARY_DIR}/cmake/FaceMapConfig.cmake INSTALL_DESTINATION lib/cmake/FaceMap)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/FaceMapConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/FaceMapConfig.cmake
              ${CMAKE_BINARY_DIR}/cmake/FaceMapConfigVersion.cmake
              ${CMAKE_SOURCE_DIR}/cmake/FaceMapPlugin.cmake
        DESTINATION lib/cmake/FaceMap)
