# Debian package: `cpack --config build/CPackConfig.cmake` (or `cmake --build build -t package`).
install(DIRECTORY ${CMAKE_SOURCE_DIR}/resources/ DESTINATION share/facemap)
install(FILES ${CMAKE_SOURCE_DIR}/packaging/linux/org.facemap.Studio.desktop
        DESTINATION share/applications)
install(FILES ${CMAKE_SOURCE_DIR}/packaging/linux/org.facemap.Studio.metainfo.xml
        DESTINATION share/metainfo)
# The icon the .desktop entry names, and the .fmproj file type it opens.
install(FILES ${CMAKE_SOURCE_DIR}/packaging/linux/org.facemap.Studio.svg
        DESTINATION share/icons/hicolor/scalable/apps)
install(FILES ${CMAKE_SOURCE_DIR}/packaging/linux/org.facemap.Studio.xml
        DESTINATION share/mime/packages)

set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "facemap-studio")
set(CPACK_PACKAGE_VENDOR "FaceMap Studio developers")
set(CPACK_PACKAGE_CONTACT "FaceMap Studio developers <facemap@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "graphics")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# RelWithDebInfo builds carry their debug info; the package does not (183 MB -> a few).
set(CPACK_STRIP_FILES ON)
include(CPack)
