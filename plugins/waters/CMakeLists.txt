# Keith Waters' muscle face (faceline/index/muscle .dat) plugin; its face ships in
# resources/faces/waters.
facemap_plugin(waters
  SOURCES waters_plugin.hpp waters_plugin.cpp info.json)
