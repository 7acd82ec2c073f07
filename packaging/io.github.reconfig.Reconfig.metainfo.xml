<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.reconfig.Reconfig</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>MIT</project_license>
  <name>Reconfig</name>
  <summary>Design one set of fabric panels that sews into two garments</summary>
  <description>
    <p>
      Reconfig takes two 3D garments, say a skirt and a crop top, finds the regions they
      can share and proposes a common set of simple four- and five-sided fabric panels that
      covers both. The designer reviews the proposed pairs, accepts, rejects or locks them,
      and exports full-size templates for printing on tiled paper, with an assembly sheet
      for each garment.
    </p>
  </description>
  <launchable type="desktop-id">io.github.reconfig.Reconfig.desktop</launchable>
  <provides><binary>reconfig-gui</binary></provides>
  <content_rating type="oars-1.1"/>
  <releases><release version="0.1.0" date="2026-12-13"/></releases>
</component>
