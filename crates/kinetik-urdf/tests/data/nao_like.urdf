<?xml version="1.0"?>
<!--
  A NAO-like humanoid (Aldebaran/SoftBank NAO H25, body version 3.3), written for kinetik's tests
  the way robot descriptions are written: a torso root, fixed tool frames (l_gripper, r_gripper,
  l_sole, r_sole, a head camera frame), gripper joints and finger mimics off the goal chains, and
  RHipYawPitch coupled to LHipYawPitch by <mimic> (on the real robot they are one motor).
  Metres and radians. Sources:
  - Link offsets (mm): N. Kofinas, "Forward and inverse kinematics for the NAO humanoid robot",
    diploma thesis, Technical University of Crete, 2012, and its NAOKinematics code: NeckOffsetZ
    126.5, ShoulderOffsetY 98, ShoulderOffsetZ 100, UpperArmLength 105, ElbowOffsetY 15,
    LowerArmLength 55.95, HandOffsetX 57.75, HandOffsetZ 12.31, HipOffsetY 50, HipOffsetZ 85,
    ThighLength 100, TibiaLength 102.9, FootHeight 45.19 (the v3.3 values of the Aldebaran
    documentation); CameraTop at x 53.9, z 67.9 from the head.
  - Joint limits (rad): the Aldebaran NAO H25 documentation's joint tables (e.g. LKneePitch
    -5.29 to 121.04 deg = -0.092346 to 2.112528, LElbowRoll -88.5 to -2 deg = -1.5446 to -0.0349;
    RKneePitch -0.103083 to 2.120198), the HipYawPitch axes at 45 deg in the y-z plane.
  - Gripper and finger joints (LHand 0..1, finger mimics 0.999899) and their 1 cm offsets are
    placeholders in the style of the ROS nao_description URDF: no goal reads them.
  The zero pose puts both elbows on their limits (straight, a singular configuration) and both
  knees straight, as issue 11 asks of a test humanoid.
-->
<robot name="nao_like">
  <link name="torso"/>
  <link name="Neck"/>
  <link name="Head"/>
  <link name="CameraTop_frame"/>
  <link name="LShoulder"/>
  <link name="LBicep"/>
  <link name="LElbow"/>
  <link name="LForeArm"/>
  <link name="l_wrist"/>
  <link name="l_gripper"/>
  <link name="LFinger_link"/>
  <link name="LFinger11_link"/>
  <link name="LThumb1_link"/>
  <link name="RShoulder"/>
  <link name="RBicep"/>
  <link name="RElbow"/>
  <link name="RForeArm"/>
  <link name="r_wrist"/>
  <link name="r_gripper"/>
  <link name="RFinger_link"/>
  <link name="RFinger11_link"/>
  <link name="RThumb1_link"/>
  <link name="LPelvis"/>
  <link name="LHip"/>
  <link name="LThigh"/>
  <link name="LTibia"/>
  <link name="LAnklePitch"/>
  <link name="l_ankle"/>
  <link name="l_sole"/>
  <link name="RPelvis"/>
  <link name="RHip"/>
  <link name="RThigh"/>
  <link name="RTibia"/>
  <link name="RAnklePitch"/>
  <link name="r_ankle"/>
  <link name="r_sole"/>
  <joint name="HeadYaw" type="revolute">
    <parent link="torso"/>
    <child link="Neck"/>
    <origin xyz="0.0 0.0 0.1265" rpy="0 0 0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.0857" upper="2.0857" effort="10" velocity="5"/>
  </joint>
  <joint name="HeadPitch" type="revolute">
    <parent link="Neck"/>
    <child link="Head"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.672" upper="0.5149" effort="10" velocity="5"/>
  </joint>
  <joint name="CameraTop_sensor_fixedjoint" type="fixed">
    <parent link="Head"/>
    <child link="CameraTop_frame"/>
    <origin xyz="0.0539 0.0 0.0679" rpy="0 0 0"/>
  </joint>
  <joint name="LShoulderPitch" type="revolute">
    <parent link="torso"/>
    <child link="LShoulder"/>
    <origin xyz="0.0 0.098 0.1" rpy="0 0 0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.0857" upper="2.0857" effort="10" velocity="5"/>
  </joint>
  <joint name="LShoulderRoll" type="revolute">
    <parent link="LShoulder"/>
    <child link="LBicep"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.3142" upper="1.3265" effort="10" velocity="5"/>
  </joint>
  <joint name="LElbowYaw" type="revolute">
    <parent link="LBicep"/>
    <child link="LElbow"/>
    <origin xyz="0.105 0.015 0.0" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-2.0857" upper="2.0857" effort="10" velocity="5"/>
  </joint>
  <joint name="LElbowRoll" type="revolute">
    <parent link="LElbow"/>
    <child link="LForeArm"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-1.5446" upper="-0.0349" effort="10" velocity="5"/>
  </joint>
  <joint name="LWristYaw" type="revolute">
    <parent link="LForeArm"/>
    <child link="l_wrist"/>
    <origin xyz="0.05595 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-1.8238" upper="1.8238" effort="10" velocity="5"/>
  </joint>
  <joint name="LHand_fixedjoint_tool" type="fixed">
    <parent link="l_wrist"/>
    <child link="l_gripper"/>
    <origin xyz="0.05775 0.0 -0.01231" rpy="0 0 0"/>
  </joint>
  <joint name="LHand" type="revolute">
    <parent link="l_wrist"/>
    <child link="LFinger_link"/>
    <origin xyz="0.05775 0.0 -0.01231" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.0" effort="10" velocity="5"/>
  </joint>
  <joint name="LFinger11" type="revolute">
    <parent link="LFinger_link"/>
    <child link="LFinger11_link"/>
    <origin xyz="0.01 0.01 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.0" effort="10" velocity="5"/>
    <mimic joint="LHand" multiplier="0.999899" offset="0.0"/>
  </joint>
  <joint name="LThumb1" type="revolute">
    <parent link="LFinger_link"/>
    <child link="LThumb1_link"/>
    <origin xyz="0.01 -0.01 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.0" effort="10" velocity="5"/>
    <mimic joint="LHand" multiplier="0.999899" offset="0.0"/>
  </joint>
  <joint name="RShoulderPitch" type="revolute">
    <parent link="torso"/>
    <child link="RShoulder"/>
    <origin xyz="0.0 -0.098 0.1" rpy="0 0 0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.0857" upper="2.0857" effort="10" velocity="5"/>
  </joint>
  <joint name="RShoulderRoll" type="revolute">
    <parent link="RShoulder"/>
    <child link="RBicep"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-1.3265" upper="0.3142" effort="10" velocity="5"/>
  </joint>
  <joint name="RElbowYaw" type="revolute">
    <parent link="RBicep"/>
    <child link="RElbow"/>
    <origin xyz="0.105 -0.015 0.0" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-2.0857" upper="2.0857" effort="10" velocity="5"/>
  </joint>
  <joint name="RElbowRoll" type="revolute">
    <parent link="RElbow"/>
    <child link="RForeArm"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0349" upper="1.5446" effort="10" velocity="5"/>
  </joint>
  <joint name="RWristYaw" type="revolute">
    <parent link="RForeArm"/>
    <child link="r_wrist"/>
    <origin xyz="0.05595 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-1.8238" upper="1.8238" effort="10" velocity="5"/>
  </joint>
  <joint name="RHand_fixedjoint_tool" type="fixed">
    <parent link="r_wrist"/>
    <child link="r_gripper"/>
    <origin xyz="0.05775 0.0 -0.01231" rpy="0 0 0"/>
  </joint>
  <joint name="RHand" type="revolute">
    <parent link="r_wrist"/>
    <child link="RFinger_link"/>
    <origin xyz="0.05775 0.0 -0.01231" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.0" effort="10" velocity="5"/>
  </joint>
  <joint name="RFinger11" type="revolute">
    <parent link="RFinger_link"/>
    <child link="RFinger11_link"/>
    <origin xyz="0.01 -0.01 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.0" effort="10" velocity="5"/>
    <mimic joint="RHand" multiplier="0.999899" offset="0.0"/>
  </joint>
  <joint name="RThumb1" type="revolute">
    <parent link="RFinger_link"/>
    <child link="RThumb1_link"/>
    <origin xyz="0.01 0.01 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.0" effort="10" velocity="5"/>
    <mimic joint="RHand" multiplier="0.999899" offset="0.0"/>
  </joint>
  <joint name="LHipYawPitch" type="revolute">
    <parent link="torso"/>
    <child link="LPelvis"/>
    <origin xyz="0.0 0.05 -0.085" rpy="0 0 0"/>
    <axis xyz="0.0 0.7071067811865476 -0.7071067811865476"/>
    <limit lower="-1.145303" upper="0.74081" effort="10" velocity="5"/>
  </joint>
  <joint name="LHipRoll" type="revolute">
    <parent link="LPelvis"/>
    <child link="LHip"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-0.379472" upper="0.790477" effort="10" velocity="5"/>
  </joint>
  <joint name="LHipPitch" type="revolute">
    <parent link="LHip"/>
    <child link="LThigh"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-1.535889" upper="0.48409" effort="10" velocity="5"/>
  </joint>
  <joint name="LKneePitch" type="revolute">
    <parent link="LThigh"/>
    <child link="LTibia"/>
    <origin xyz="0.0 0.0 -0.1" rpy="0 0 0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.092346" upper="2.112528" effort="10" velocity="5"/>
  </joint>
  <joint name="LAnklePitch" type="revolute">
    <parent link="LTibia"/>
    <child link="LAnklePitch"/>
    <origin xyz="0.0 0.0 -0.1029" rpy="0 0 0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-1.189516" upper="0.922747" effort="10" velocity="5"/>
  </joint>
  <joint name="LAnkleRoll" type="revolute">
    <parent link="LAnklePitch"/>
    <child link="l_ankle"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-0.39788" upper="0.769001" effort="10" velocity="5"/>
  </joint>
  <joint name="LLeg_effector_fixedjoint" type="fixed">
    <parent link="l_ankle"/>
    <child link="l_sole"/>
    <origin xyz="0.0 0.0 -0.04519" rpy="0 0 0"/>
  </joint>
  <joint name="RHipYawPitch" type="revolute">
    <parent link="torso"/>
    <child link="RPelvis"/>
    <origin xyz="0.0 -0.05 -0.085" rpy="0 0 0"/>
    <axis xyz="0.0 0.7071067811865476 0.7071067811865476"/>
    <limit lower="-1.145303" upper="0.74081" effort="10" velocity="5"/>
    <mimic joint="LHipYawPitch" multiplier="1.0" offset="0.0"/>
  </joint>
  <joint name="RHipRoll" type="revolute">
    <parent link="RPelvis"/>
    <child link="RHip"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-0.790477" upper="0.379472" effort="10" velocity="5"/>
  </joint>
  <joint name="RHipPitch" type="revolute">
    <parent link="RHip"/>
    <child link="RThigh"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-1.535889" upper="0.48409" effort="10" velocity="5"/>
  </joint>
  <joint name="RKneePitch" type="revolute">
    <parent link="RThigh"/>
    <child link="RTibia"/>
    <origin xyz="0.0 0.0 -0.1" rpy="0 0 0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.103083" upper="2.120198" effort="10" velocity="5"/>
  </joint>
  <joint name="RAnklePitch" type="revolute">
    <parent link="RTibia"/>
    <child link="RAnklePitch"/>
    <origin xyz="0.0 0.0 -0.1029" rpy="0 0 0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-1.186448" upper="0.932056" effort="10" velocity="5"/>
  </joint>
  <joint name="RAnkleRoll" type="revolute">
    <parent link="RAnklePitch"/>
    <child link="r_ankle"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-0.768992" upper="0.397935" effort="10" velocity="5"/>
  </joint>
  <joint name="RLeg_effector_fixedjoint" type="fixed">
    <parent link="r_ankle"/>
    <child link="r_sole"/>
    <origin xyz="0.0 0.0 -0.04519" rpy="0 0 0"/>
  </joint>
</robot>
