facemap_test(test_waters SOURCES test_waters.cpp LIBRARIES FaceMap::io)
# Loads the built plugin from lib/facemap/plugins, so it must be built first.
facemap_test(test_waters_plugin SOURCES test_waters_plugin.cpp LIBRARIES FaceMap::plugin)
add_dependencies(test_waters_plugin waters)
