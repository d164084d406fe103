<?xml version="1.0"?>
<!--
  kinetik-collision's test arm, written by make_arm.py (do not edit; rerun the script).

  A UR5-like arm. Kinematics: those of kinetik-urdf's tests/data/ur5.urdf (ur_description's
  ur_macro.xacro with config/ur5/default_kinematics.yaml), i.e. Universal Robots' published UR5 DH
  table d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823 m
  (alpha1 = alpha4 = pi/2, alpha5 = -pi/2), with ur5.urdf's base_link -> base_link_inertia
  rotation (rpy 0 0 pi) folded into shoulder_pan_joint's origin. Limits: +-2 pi, elbow +-pi
  (ur5 joint_limits.yaml).

  Collision geometry (see README.md): a 24-segment cylinder mesh per moving link and the base,
  around its piece of the kinematic skeleton; radii approximate the UR5's published outer shells
  (base 0.075, shoulder and upper arm 0.06, forearm 0.05, wrists 0.045 m), they are not measured.
  Plus an invented mounting-plate box under the base, an invented tool ball on wrist_3 and a
  RealSense-D435-sized box on camera_link (fixed to the forearm, off the base -> tool0 chain).
  forearm_mm.stl is in millimetres (scale 0.001); wrist_2.stl is referred to relative to this
  file's folder; shoulder.stl is ASCII STL, the others binary.
-->
<robot name="kinetik_test_arm">
  <link name="world"/>
  <link name="base_link">
    <!-- r = 0.075 m, along the link's z axis from 0 to 0.089159 m -->
    <visual>
      <geometry>
        <mesh filename="package://kinetik_test_arm/meshes/base.stl"/>
      </geometry>
    </visual>
    <collision name="base_shell">
      <geometry>
        <mesh filename="package://kinetik_test_arm/meshes/base.stl"/>
      </geometry>
    </collision>
    <collision name="mounting_plate">
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry>
        <box size="0.2 0.2 0.02"/>
      </geometry>
    </collision>
  </link>
  <link name="shoulder_link">
    <!-- r = 0.06 m, along the link's y axis from -0.06 to 0.06 m -->
    <visual>
      <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
      <geometry>
        <mesh filename="package://kinetik_test_arm/meshes/shoulder.stl"/>
      </geometry>
    </visual>
    <collision name="shoulder_shell">
      <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
      <geometry>
        <mesh filename="package://kinetik_test_arm/meshes/shoulder.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="upper_arm_link">
    <!-- r = 0.06 m, along the link's x axis from -0.485 to 0.06 m -->
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <mesh filename="package://kinetik_test_arm/meshes/upper_arm.stl"/>
      </geometry>
    </visual>
    <collision name="upper_arm_shell">
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <mesh filename="package://kinetik_test_arm/meshes/upper_arm.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="forearm_link">
    <!-- r = 0.05 m, along the link's x axis from -0.44225 to 0.05 m -->
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <mesh filename="package://kinetik_test_arm/meshes/forearm_mm.stl" scale="0.001 0.001 0.001"/>
      </geometry>
    </visual>
    <collision name="forearm_shell">
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <mesh filename="package://kinetik_test_arm/meshes/forearm_mm.stl" scale="0.001 0.001 0.001"/>
      </geometry>
    </collision>
  </link>
  <link name="wrist_1_link">
    <!-- r = 0.045 m, along the link's z axis from -0.15415 to 0.045 m -->
    <visual>
      <geometry>
        <mesh filename="package://kinetik_test_arm/meshes/wrist_1.stl"/>
      </geometry>
    </visual>
    <collision name="wrist_1_shell">
      <geometry>
        <mesh filename="package://kinetik_test_arm/meshes/wrist_1.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="wrist_2_link">
    <!-- r = 0.045 m, along the link's z axis from -0.13965 to 0.045 m -->
    <visual>
      <geometry>
        <mesh filename="kinetik_test_arm/meshes/wrist_2.stl"/>
      </geometry>
    </visual>
    <collision name="wrist_2_shell">
      <geometry>
        <mesh filename="kinetik_test_arm/meshes/wrist_2.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="wrist_3_link">
    <!-- r = 0.045 m, along the link's z axis from -0.1273 to 0 m -->
    <visual>
      <geometry>
        <mesh filename="package://kinetik_test_arm/meshes/wrist_3.stl"/>
      </geometry>
    </visual>
    <collision name="wrist_3_shell">
      <geometry>
        <mesh filename="package://kinetik_test_arm/meshes/wrist_3.stl"/>
      </geometry>
    </collision>
    <collision name="tool_ball">
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.04"/>
      </geometry>
    </collision>
  </link>
  <link name="flange"/>
  <link name="tool0"/>
  <link name="camera_link">
    <collision name="camera_body">
      <geometry>
        <box size="0.025 0.09 0.025"/>
      </geometry>
    </collision>
  </link>
  <joint name="world_joint" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.141592653589793"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.141592653589793"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150.0" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0.10915" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 -0.09465 -1.941303950897609e-11" rpy="1.570796327 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0.0823 -1.688001216681175e-11" rpy="1.570796326589793 3.141592653589793 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_3-flange" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="flange"/>
    <origin xyz="0 0 0" rpy="0 -1.5707963267948966 -1.5707963267948966"/>
  </joint>
  <joint name="flange-tool0" type="fixed">
    <parent link="flange"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 3.141592653589793 1.5707963267948966"/>
  </joint>
  <joint name="camera_joint" type="fixed">
    <parent link="forearm_link"/>
    <child link="camera_link"/>
    <origin xyz="-0.2 0 0.06" rpy="0 0 0"/>
  </joint>
</robot>
