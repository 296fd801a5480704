<?xml version="1.0" encoding="UTF-8"?>
<!-- The project files the studio opens (Exec=facemap-studio %f in the .desktop entry). -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-facemap-project">
    <comment>FaceMap Studio project</comment>
    <sub-class-of type="application/json"/>
    <glob pattern="*.fmproj"/>
    <icon name="org.facemap.Studio"/>
  </mime-type>
</mime-info>
