<?xml version="1.0"?>
<!--
  An xArm7-like 7-DOF arm, written for kinetik's tests from the modified-DH table UFACTORY
  publishes for the xArm 7 (xArm user manual, "kinematic parameters"; as transcribed here, not
  checked against the manual in this repository, hence "-like"):

    joint  a_{i-1} (m)  d_i (m)   alpha_{i-1}   limits (rad)
    1      0            0.267      0            [-2pi, 2pi]
    2      0            0         -pi/2         [-2.059, 2.0944]
    3      0            0.293      pi/2         [-2pi, 2pi]
    4      0.0525       0          pi/2         [-0.19198, 3.927]
    5      0.0775       0.3425     pi/2         [-2pi, 2pi]
    6      0            0          pi/2         [-1.69297, pi]
    7      0.076        0.097     -pi/2         [-2pi, 2pi]

  A modified-DH row RotX(alpha) TransX(a) RotZ(theta) TransZ(d) is the URDF joint origin
  xyz = (a, -d sin(alpha), d cos(alpha)), rpy = (alpha, 0, 0), axis z (TransZ commutes with
  RotZ). As real descriptions are written, the chain has fixed joints around it: the world to
  the base, the last link to the flange (link_eef), and a tool centre point 0.1 m out along
  the flange's z axis.
-->
<robot name="xarm7_like">
  <link name="world"/>
  <joint name="world_joint" type="fixed">
    <parent link="world"/>
    <child link="link_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="link_base"/>
  <joint name="joint1" type="revolute">
    <parent link="link_base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.267" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="50" velocity="3.14"/>
  </joint>
  <link name="link1"/>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.059" upper="2.0944" effort="50" velocity="3.14"/>
  </joint>
  <link name="link2"/>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 -0.293 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="30" velocity="3.14"/>
  </joint>
  <link name="link3"/>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0525 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.19198" upper="3.927" effort="30" velocity="3.14"/>
  </joint>
  <link name="link4"/>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.0775 -0.3425 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="20" velocity="3.14"/>
  </joint>
  <link name="link5"/>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.69297" upper="3.141592653589793" effort="20" velocity="3.14"/>
  </joint>
  <link name="link6"/>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0.076 0.097 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="20" velocity="3.14"/>
  </joint>
  <link name="link7"/>
  <joint name="joint_eef" type="fixed">
    <parent link="link7"/>
    <child link="link_eef"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="link_eef"/>
  <joint name="joint_tcp" type="fixed">
    <parent link="link_eef"/>
    <child link="link_tcp"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <link name="link_tcp"/>
</robot>
