# CANDIDE-3 (WFM) face-model plugin; its face ships in resources/faces/candide3.
facemap_plugin(candide3
  SOURCES candide3_plugin.hpp candide3_plugin.cpp info.json)
