<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>org.facemap.Studio</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>MIT</project_license>
  <name>FaceMap Studio</name>
  <summary>Clone facial expressions between different faces, rigs and robots</summary>
  <description>
    <p>
      FaceMap Studio takes the expressions of one parameterised face and finds the parameters
      that make a different face show the same expressions: another mesh, another resolution,
      another kind of rig, or a robot. Faces are compared in a space of fuzzy membership
      functions; subtractive clustering and particle swarm optimisation train the mapping per
      face region, and the result is a lookup table scored by reflexive mapping.
    </p>
    <p>The pipeline is laid out as editable nodes, with 3D viewports and live training plots.
      A command-line tool runs the same pipeline files unattended.</p>
  </description>
  <launchable type="desktop-id">org.facemap.Studio.desktop</launchable>
  <categories><category>Graphics</category><category>Science</category></categories>
  <provides><binary>facemap-studio</binary><binary>facemap</binary></provides>
  <content_rating type="oars-1.1"/>
  <releases><release version="0.1.0" date="2026-12-13"/></releases>
</component>
