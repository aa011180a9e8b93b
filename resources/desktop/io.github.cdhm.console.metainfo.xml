<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.cdhm.console</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>LicenseRef-proprietary</project_license>
  <name>CDHM operator console</name>
  <summary>Operate a cable-driven snake arm, or its simulation</summary>
  <description>
    <p>
      The operator workstation of a cable-driven hyper-redundant manipulator: the puller-follower
      controller and the CAN driver of its EPOS2 drives, a 3D view of the arm with per-cable gauges
      and live charts, joint targets, trajectories and live steering while the arm is fed, and a
      simulated arm for tests and demonstrations.
    </p>
  </description>
  <launchable type="desktop-id">cdhm-console.desktop</launchable>
  <content_rating type="oars-1.1"/>
  <provides>
    <binary>cdhm-console</binary>
    <binary>cdhm</binary>
  </provides>
  <categories>
    <category>Science</category>
    <category>Engineering</category>
  </categories>
</component>
