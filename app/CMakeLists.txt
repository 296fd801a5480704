add_subdirectory(cli)
if(FACEMAP_BUILD_GUI)
  add_subdirectory(studio)
endif()
