<?xml version="1.0"?>
<!-- A minimal ROS package manifest, so that package://kinetik_test_arm/ resolves with ROS tools too.
     Written by make_arm.py. -->
<package format="3">
  <name>kinetik_test_arm</name>
  <version>0.1.0</version>
  <description>kinetik-collision's test arm meshes</description>
  <maintainer email="kinetik@example.invalid">kinetik</maintainer>
  <license>MIT OR Apache-2.0</license>
</package>
