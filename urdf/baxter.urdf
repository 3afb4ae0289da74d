<?xml version="1.0"?>
<!--
  Baxter (Rethink Robotics) with the electric gripper, for cogbaxter.

  Kinematic parameters (joint origins, axes, limits, efforts, velocities, the hand camera and
  the electric gripper's finger placement) are Baxter's published values from
  RethinkRobotics/baxter_common (baxter_description, rethink_ee_description, BSD licence).
  The geometry is primitive shapes only (no meshes): the arm links are the published collision
  cylinders (radius 0.06 m); torso, pedestal and head are boxes and cylinders sized to match
  the robot roughly. No inertial data: cogbaxter moves the arms kinematically.

  Frames:
  - base: the torso frame (x forward, y left, z up), 0.93 m above the floor.
  - <side>_hand: the wrist flange, 0.11355 m beyond w2 along its z axis.
  - <side>_gripper_base: hand + 0.025 m along z; the plain baxter.urdf calls this point
    <side>_gripper (its q = 0 reference position is measured here).
  - <side>_gripper: the tip frame the controllers target, at the fingertips of the
    extended-narrow fingers: gripper_base + 0.1327 m, i.e. hand + 0.1577 m along z (the paddle
    pads end 3.5 mm further), same orientation as the hand (z out of the hand, fingers closing
    along y).
  - <side>_hand_camera: the published rpy (0 0 -pi/2) keeps z along the hand's z axis, i.e.
    out of the hand along the optical axis, with x = -y_hand and y = +x_hand. That is the
    OpenCV optical convention (z forward, x right, y down in the image): image rows run along
    the hand's +x, so the fingers appear in the upper half of the image.
  - Fingers: <side>_gripper_l_finger (on +y) and <side>_gripper_r_finger (on -y) slide along
    the gripper's y axis; 0 is closed (16 mm between the finger pads), 0.020833 m each is open
    (58 mm). The r finger mimics the l finger with multiplier -1.
-->
<robot name="baxter">
  <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
  <material name="dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
  <material name="black"><color rgba="0.05 0.05 0.05 1"/></material>
  <material name="silver"><color rgba="0.7 0.7 0.72 1"/></material>
  <material name="camera_blue"><color rgba="0 0 1 0.8"/></material>

  <!-- The torso frame of the paper: x forward, y left, z up. -->
  <link name="base"/>
  <link name="torso">
    <visual>
      <origin xyz="-0.05 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.3 0.36 0.9"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.05 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.3 0.36 0.9"/></geometry>
    </collision>
  </link>
  <link name="pedestal">
    <visual>
      <origin xyz="-0.04 0 -0.475" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.3"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.04 0 -0.475" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.3"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.04 0 -0.775" rpy="0 0 0"/>
      <geometry><box size="0.92 0.83 0.3"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.04 0 -0.775" rpy="0 0 0"/>
      <geometry><box size="0.92 0.83 0.3"/></geometry>
    </collision>
  </link>
  <link name="head">
    <visual>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.27 0.2"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.27 0.2"/></geometry>
    </collision>
  </link>
  <joint name="torso_t0" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="torso"/>
  </joint>
  <joint name="pedestal_fixed" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="pedestal"/>
  </joint>
  <joint name="head_pan" type="revolute">
    <origin xyz="0.06 0 0.686" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="head"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="50000" velocity="10000"/>
  </joint>

  <!-- left arm -->
  <link name="left_arm_mount"/>
  <link name="left_upper_shoulder">
    <visual>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
    </collision>
  </link>
  <link name="left_lower_shoulder">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
  </link>
  <!-- Second cylinder: the published upper-elbow body (hung from the lower shoulder there); symmetric about the e0 axis, so it can ride on this link. -->
  <link name="left_upper_elbow">
    <visual>
      <origin xyz="0 0 -0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.107"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.107"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.1415" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.273"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1415" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.273"/></geometry>
    </collision>
  </link>
  <link name="left_lower_elbow">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
  </link>
  <!-- Second cylinder: the published upper-forearm body, moved onto this link as for the upper elbow. -->
  <link name="left_upper_forearm">
    <visual>
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.088"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.088"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.12041" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.272"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.12041" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.272"/></geometry>
    </collision>
  </link>
  <link name="left_lower_forearm">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="left_wrist">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.165"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.165"/></geometry>
    </collision>
  </link>
  <link name="left_hand">
    <visual>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
    </collision>
  </link>
  <link name="left_hand_camera">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.01"/></geometry>
      <material name="camera_blue"/>
    </visual>
  </link>
  <link name="left_gripper_base">
    <visual>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
      <material name="silver"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
    </collision>
  </link>
  <!-- Extended-narrow finger (slot 2): the finger bar, then its paddle tip. -->
  <link name="left_gripper_l_finger">
    <visual>
      <origin xyz="0 0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
    </collision>
  </link>
  <!-- Extended-narrow finger (slot 2): the finger bar, then its paddle tip. -->
  <link name="left_gripper_r_finger">
    <visual>
      <origin xyz="0 -0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 -0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 -0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 -0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
    </collision>
  </link>
  <!-- Tip frame at the fingertips (the paddle pads end 3.5 mm beyond it). -->
  <link name="left_gripper"/>
  <joint name="left_torso_arm_mount" type="fixed">
    <origin xyz="0.024645 0.219645 0.118588" rpy="0 0 0.7854"/>
    <parent link="torso"/>
    <child link="left_arm_mount"/>
  </joint>
  <joint name="left_s0" type="revolute">
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <parent link="left_arm_mount"/>
    <child link="left_upper_shoulder"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70167993878" upper="1.70167993878" effort="50" velocity="1.5"/>
  </joint>
  <joint name="left_s1" type="revolute">
    <origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/>
    <parent link="left_upper_shoulder"/>
    <child link="left_lower_shoulder"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" effort="100" velocity="1.5"/>
  </joint>
  <joint name="left_e0" type="revolute">
    <origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <parent link="left_lower_shoulder"/>
    <child link="left_upper_elbow"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05417993878" upper="3.05417993878" effort="50" velocity="1.5"/>
  </joint>
  <joint name="left_e1" type="revolute">
    <origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/>
    <parent link="left_upper_elbow"/>
    <child link="left_lower_elbow"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" effort="50" velocity="1.5"/>
  </joint>
  <joint name="left_w0" type="revolute">
    <origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <parent link="left_lower_elbow"/>
    <child link="left_upper_forearm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4"/>
  </joint>
  <joint name="left_w1" type="revolute">
    <origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/>
    <parent link="left_upper_forearm"/>
    <child link="left_lower_forearm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="2.094" effort="15" velocity="4"/>
  </joint>
  <joint name="left_w2" type="revolute">
    <origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <parent link="left_lower_forearm"/>
    <child link="left_wrist"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4"/>
  </joint>
  <joint name="left_hand" type="fixed">
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
    <parent link="left_wrist"/>
    <child link="left_hand"/>
  </joint>
  <joint name="left_hand_camera" type="fixed">
    <origin xyz="0.03825 0.012 0.015355" rpy="0 0 -1.57079632679"/>
    <parent link="left_hand"/>
    <child link="left_hand_camera"/>
  </joint>
  <joint name="left_gripper_base" type="fixed">
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <parent link="left_hand"/>
    <child link="left_gripper_base"/>
  </joint>
  <joint name="left_gripper_l_finger_joint" type="prismatic">
    <origin xyz="0 -0.0015 0.02" rpy="0 0 0"/>
    <parent link="left_gripper_base"/>
    <child link="left_gripper_l_finger"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.020833" effort="20" velocity="5"/>
  </joint>
  <joint name="left_gripper_r_finger_joint" type="prismatic">
    <origin xyz="0 0.0015 0.02" rpy="0 0 0"/>
    <parent link="left_gripper_base"/>
    <child link="left_gripper_r_finger"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.020833" upper="0" effort="20" velocity="5"/>
    <mimic joint="left_gripper_l_finger_joint" multiplier="-1" offset="0"/>
  </joint>
  <joint name="left_endpoint" type="fixed">
    <origin xyz="0 0 0.1327" rpy="0 0 0"/>
    <parent link="left_gripper_base"/>
    <child link="left_gripper"/>
  </joint>

  <!-- right arm -->
  <link name="right_arm_mount"/>
  <link name="right_upper_shoulder">
    <visual>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
    </collision>
  </link>
  <link name="right_lower_shoulder">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
  </link>
  <!-- Second cylinder: the published upper-elbow body (hung from the lower shoulder there); symmetric about the e0 axis, so it can ride on this link. -->
  <link name="right_upper_elbow">
    <visual>
      <origin xyz="0 0 -0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.107"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.107"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.1415" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.273"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1415" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.273"/></geometry>
    </collision>
  </link>
  <link name="right_lower_elbow">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
  </link>
  <!-- Second cylinder: the published upper-forearm body, moved onto this link as for the upper elbow. -->
  <link name="right_upper_forearm">
    <visual>
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.088"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.088"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.12041" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.272"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.12041" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.272"/></geometry>
    </collision>
  </link>
  <link name="right_lower_forearm">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
      <material name="baxter_red"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="right_wrist">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.165"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.165"/></geometry>
    </collision>
  </link>
  <link name="right_hand">
    <visual>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
    </collision>
  </link>
  <link name="right_hand_camera">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.01"/></geometry>
      <material name="camera_blue"/>
    </visual>
  </link>
  <link name="right_gripper_base">
    <visual>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
      <material name="silver"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
    </collision>
  </link>
  <!-- Extended-narrow finger (slot 2): the finger bar, then its paddle tip. -->
  <link name="right_gripper_l_finger">
    <visual>
      <origin xyz="0 0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
    </collision>
  </link>
  <!-- Extended-narrow finger (slot 2): the finger bar, then its paddle tip. -->
  <link name="right_gripper_r_finger">
    <visual>
      <origin xyz="0 -0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 -0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 -0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 -0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
    </collision>
  </link>
  <!-- Tip frame at the fingertips (the paddle pads end 3.5 mm beyond it). -->
  <link name="right_gripper"/>
  <joint name="right_torso_arm_mount" type="fixed">
    <origin xyz="0.024645 -0.219645 0.118588" rpy="0 0 -0.7854"/>
    <parent link="torso"/>
    <child link="right_arm_mount"/>
  </joint>
  <joint name="right_s0" type="revolute">
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <parent link="right_arm_mount"/>
    <child link="right_upper_shoulder"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70167993878" upper="1.70167993878" effort="50" velocity="1.5"/>
  </joint>
  <joint name="right_s1" type="revolute">
    <origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/>
    <parent link="right_upper_shoulder"/>
    <child link="right_lower_shoulder"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" effort="100" velocity="1.5"/>
  </joint>
  <joint name="right_e0" type="revolute">
    <origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <parent link="right_lower_shoulder"/>
    <child link="right_upper_elbow"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05417993878" upper="3.05417993878" effort="50" velocity="1.5"/>
  </joint>
  <joint name="right_e1" type="revolute">
    <origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/>
    <parent link="right_upper_elbow"/>
    <child link="right_lower_elbow"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" effort="50" velocity="1.5"/>
  </joint>
  <joint name="right_w0" type="revolute">
    <origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <parent link="right_lower_elbow"/>
    <child link="right_upper_forearm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4"/>
  </joint>
  <joint name="right_w1" type="revolute">
    <origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/>
    <parent link="right_upper_forearm"/>
    <child link="right_lower_forearm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="2.094" effort="15" velocity="4"/>
  </joint>
  <joint name="right_w2" type="revolute">
    <origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <parent link="right_lower_forearm"/>
    <child link="right_wrist"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4"/>
  </joint>
  <joint name="right_hand" type="fixed">
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
    <parent link="right_wrist"/>
    <child link="right_hand"/>
  </joint>
  <joint name="right_hand_camera" type="fixed">
    <origin xyz="0.03825 0.012 0.015355" rpy="0 0 -1.57079632679"/>
    <parent link="right_hand"/>
    <child link="right_hand_camera"/>
  </joint>
  <joint name="right_gripper_base" type="fixed">
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <parent link="right_hand"/>
    <child link="right_gripper_base"/>
  </joint>
  <joint name="right_gripper_l_finger_joint" type="prismatic">
    <origin xyz="0 -0.0015 0.02" rpy="0 0 0"/>
    <parent link="right_gripper_base"/>
    <child link="right_gripper_l_finger"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.020833" effort="20" velocity="5"/>
  </joint>
  <joint name="right_gripper_r_finger_joint" type="prismatic">
    <origin xyz="0 0.0015 0.02" rpy="0 0 0"/>
    <parent link="right_gripper_base"/>
    <child link="right_gripper_r_finger"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.020833" upper="0" effort="20" velocity="5"/>
    <mimic joint="right_gripper_l_finger_joint" multiplier="-1" offset="0"/>
  </joint>
  <joint name="right_endpoint" type="fixed">
    <origin xyz="0 0 0.1327" rpy="0 0 0"/>
    <parent link="right_gripper_base"/>
    <child link="right_gripper"/>
  </joint>

</robot>
