<?xml version="1.0"?>
<package format="2">
  <name>drake_launch_models</name>
  <version>0.1.0</version>
  <description>SDFormat model and hull meshes of the drake-launch system
  (ship stern, ramp with pontoon, lifesaving module).</description>
  <maintainer email="drake-launch@example.org">drake-launch</maintainer>
  <license>BSD-3-Clause</license>
</package>
