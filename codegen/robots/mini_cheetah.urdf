<?xml version="1.0"?>
<!--
  Mini Cheetah, the quadruped of the paper's high-speed self-collision test, written from the robots' data sheet
  (docs/robots.md; its source: the public MIT Cheetah-Software model). Units SI. Body frame x forward,
  y left, z up. Leg order FR, FL, HR, HL (the order of the data sheet's source, and of docs/model-api.md);
  per leg abduction (x), hip (y), knee (y). Right-leg y offsets and the y-products of inertia are the left ones
  mirrored; hind legs use the front legs' link data (x offsets of the joints mirrored only).
  The extensions (capsule, transmission fields, foot) are described in pat.urdf and codegen/README.md; every
  choice the data sheet leaves open is listed in codegen/README.md ("Mini Cheetah: choices").
-->
<robot name="mini_cheetah">

  <link name="body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.3"/>
      <inertia ixx="11253e-6" ixy="0" ixz="0" iyy="36203e-6" iyz="0" izz="42673e-6"/>
    </inertial>
    <collision name="body_box">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.38 0.098 0.10"/></geometry>
    </collision>
  </link>

  <!-- ============================== front right leg ============================== -->
  <joint name="front_right_abad" type="revolute">
    <parent link="body"/>
    <child link="front_right_abad_link"/>
    <origin xyz="0.19 -0.049 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="18.0" velocity="40.0"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="front_right_abad_link">
    <inertial>
      <origin xyz="0 -0.036 0" rpy="0 0 0"/>
      <mass value="0.54"/>
      <inertia ixx="381e-6" ixy="-5.8e-05" ixz="0.45e-6" iyy="560e-6" iyz="-9.5e-07" izz="444e-6"/>
    </inertial>
  </link>
  <joint name="front_right_abad_rotor_mount" type="fixed">
    <parent link="body"/>
    <child link="front_right_abad_rotor"/>
    <origin xyz="0.19 -0.049 0" rpy="0 0 0"/>
  </joint>
  <link name="front_right_abad_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="63e-6" ixy="0" ixz="0" iyy="33e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <joint name="front_right_hip" type="revolute">
    <parent link="front_right_abad_link"/>
    <child link="front_right_thigh"/>
    <origin xyz="0 -0.062 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="18.0" velocity="40.0"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="front_right_thigh">
    <inertial>
      <origin xyz="0 -0.016 -0.02" rpy="0 0 0"/>
      <mass value="0.634"/>
      <!-- Data sheet: ixy = +-245e-6, dropped as for Pat (triangle inequality; codegen/README.md). -->
      <inertia ixx="1983e-6" ixy="0" ixz="13e-6" iyy="2103e-6" iyz="-1.5e-06" izz="408e-6"/>
    </inertial>
    <collision name="front_right_thigh_capsule">
      <origin xyz="0 0 -0.1045" rpy="3.141592653589793 0 0"/>
      <geometry><capsule radius="0.02" length="0.209"/></geometry>
    </collision>
  </link>
  <joint name="front_right_hip_rotor_mount" type="fixed">
    <parent link="front_right_abad_link"/>
    <child link="front_right_hip_rotor"/>
    <origin xyz="0 -0.062 0" rpy="0 0 0"/>
  </joint>
  <link name="front_right_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="33e-6" ixy="0" ixz="0" iyy="63e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <joint name="front_right_knee" type="revolute">
    <parent link="front_right_thigh"/>
    <child link="front_right_shank"/>
    <origin xyz="0 0 -0.209" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.8" effort="27.99" velocity="25.72"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="front_right_shank">
    <inertial>
      <origin xyz="0 0 -0.061" rpy="0 0 0"/>
      <mass value="0.064"/>
      <inertia ixx="245e-6" ixy="0" ixz="0" iyy="248e-6" iyz="0" izz="6e-6"/>
    </inertial>
    <!-- Knee to foot. -->
    <collision name="front_right_shank_capsule">
      <origin xyz="0 -0.002 -0.0975" rpy="3.121082709450347 0 0"/>
      <geometry><capsule radius="0.015" length="0.1950410213262841"/></geometry>
    </collision>
  </link>
  <joint name="front_right_knee_rotor_mount" type="fixed">
    <parent link="front_right_thigh"/>
    <child link="front_right_knee_rotor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="front_right_knee_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="33e-6" ixy="0" ixz="0" iyy="63e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <!-- The newer public model's foot location. -->
  <joint name="front_right_foot_fixed" type="fixed">
    <parent link="front_right_shank"/>
    <child link="front_right_foot"/>
    <origin xyz="0 -0.004 -0.195" rpy="0 0 0"/>
  </joint>
  <link name="front_right_foot">
    <collision name="front_right_foot_sphere">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>

  <!-- ============================== front left leg ============================== -->
  <joint name="front_left_abad" type="revolute">
    <parent link="body"/>
    <child link="front_left_abad_link"/>
    <origin xyz="0.19 0.049 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="18.0" velocity="40.0"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="front_left_abad_link">
    <inertial>
      <origin xyz="0 0.036 0" rpy="0 0 0"/>
      <mass value="0.54"/>
      <inertia ixx="381e-6" ixy="5.8e-05" ixz="0.45e-6" iyy="560e-6" iyz="9.5e-07" izz="444e-6"/>
    </inertial>
  </link>
  <joint name="front_left_abad_rotor_mount" type="fixed">
    <parent link="body"/>
    <child link="front_left_abad_rotor"/>
    <origin xyz="0.19 0.049 0" rpy="0 0 0"/>
  </joint>
  <link name="front_left_abad_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="63e-6" ixy="0" ixz="0" iyy="33e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <joint name="front_left_hip" type="revolute">
    <parent link="front_left_abad_link"/>
    <child link="front_left_thigh"/>
    <origin xyz="0 0.062 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="18.0" velocity="40.0"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="front_left_thigh">
    <inertial>
      <origin xyz="0 0.016 -0.02" rpy="0 0 0"/>
      <mass value="0.634"/>
      <!-- Data sheet: ixy = +-245e-6, dropped as for Pat (triangle inequality; codegen/README.md). -->
      <inertia ixx="1983e-6" ixy="0" ixz="13e-6" iyy="2103e-6" iyz="1.5e-06" izz="408e-6"/>
    </inertial>
    <collision name="front_left_thigh_capsule">
      <origin xyz="0 0 -0.1045" rpy="3.141592653589793 0 0"/>
      <geometry><capsule radius="0.02" length="0.209"/></geometry>
    </collision>
  </link>
  <joint name="front_left_hip_rotor_mount" type="fixed">
    <parent link="front_left_abad_link"/>
    <child link="front_left_hip_rotor"/>
    <origin xyz="0 0.062 0" rpy="0 0 0"/>
  </joint>
  <link name="front_left_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="33e-6" ixy="0" ixz="0" iyy="63e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <joint name="front_left_knee" type="revolute">
    <parent link="front_left_thigh"/>
    <child link="front_left_shank"/>
    <origin xyz="0 0 -0.209" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.8" effort="27.99" velocity="25.72"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="front_left_shank">
    <inertial>
      <origin xyz="0 0 -0.061" rpy="0 0 0"/>
      <mass value="0.064"/>
      <inertia ixx="245e-6" ixy="0" ixz="0" iyy="248e-6" iyz="0" izz="6e-6"/>
    </inertial>
    <!-- Knee to foot. -->
    <collision name="front_left_shank_capsule">
      <origin xyz="0 0.002 -0.0975" rpy="-3.121082709450347 0 0"/>
      <geometry><capsule radius="0.015" length="0.1950410213262841"/></geometry>
    </collision>
  </link>
  <joint name="front_left_knee_rotor_mount" type="fixed">
    <parent link="front_left_thigh"/>
    <child link="front_left_knee_rotor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="front_left_knee_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="33e-6" ixy="0" ixz="0" iyy="63e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <!-- The newer public model's foot location. -->
  <joint name="front_left_foot_fixed" type="fixed">
    <parent link="front_left_shank"/>
    <child link="front_left_foot"/>
    <origin xyz="0 0.004 -0.195" rpy="0 0 0"/>
  </joint>
  <link name="front_left_foot">
    <collision name="front_left_foot_sphere">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>

  <!-- ============================== hind right leg ============================== -->
  <joint name="hind_right_abad" type="revolute">
    <parent link="body"/>
    <child link="hind_right_abad_link"/>
    <origin xyz="-0.19 -0.049 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="18.0" velocity="40.0"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="hind_right_abad_link">
    <inertial>
      <origin xyz="0 -0.036 0" rpy="0 0 0"/>
      <mass value="0.54"/>
      <inertia ixx="381e-6" ixy="-5.8e-05" ixz="0.45e-6" iyy="560e-6" iyz="-9.5e-07" izz="444e-6"/>
    </inertial>
  </link>
  <joint name="hind_right_abad_rotor_mount" type="fixed">
    <parent link="body"/>
    <child link="hind_right_abad_rotor"/>
    <origin xyz="-0.19 -0.049 0" rpy="0 0 0"/>
  </joint>
  <link name="hind_right_abad_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="63e-6" ixy="0" ixz="0" iyy="33e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <joint name="hind_right_hip" type="revolute">
    <parent link="hind_right_abad_link"/>
    <child link="hind_right_thigh"/>
    <origin xyz="0 -0.062 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="18.0" velocity="40.0"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="hind_right_thigh">
    <inertial>
      <origin xyz="0 -0.016 -0.02" rpy="0 0 0"/>
      <mass value="0.634"/>
      <!-- Data sheet: ixy = +-245e-6, dropped as for Pat (triangle inequality; codegen/README.md). -->
      <inertia ixx="1983e-6" ixy="0" ixz="13e-6" iyy="2103e-6" iyz="-1.5e-06" izz="408e-6"/>
    </inertial>
    <collision name="hind_right_thigh_capsule">
      <origin xyz="0 0 -0.1045" rpy="3.141592653589793 0 0"/>
      <geometry><capsule radius="0.02" length="0.209"/></geometry>
    </collision>
  </link>
  <joint name="hind_right_hip_rotor_mount" type="fixed">
    <parent link="hind_right_abad_link"/>
    <child link="hind_right_hip_rotor"/>
    <origin xyz="0 -0.062 0" rpy="0 0 0"/>
  </joint>
  <link name="hind_right_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="33e-6" ixy="0" ixz="0" iyy="63e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <joint name="hind_right_knee" type="revolute">
    <parent link="hind_right_thigh"/>
    <child link="hind_right_shank"/>
    <origin xyz="0 0 -0.209" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.8" effort="27.99" velocity="25.72"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="hind_right_shank">
    <inertial>
      <origin xyz="0 0 -0.061" rpy="0 0 0"/>
      <mass value="0.064"/>
      <inertia ixx="245e-6" ixy="0" ixz="0" iyy="248e-6" iyz="0" izz="6e-6"/>
    </inertial>
    <!-- Knee to foot. -->
    <collision name="hind_right_shank_capsule">
      <origin xyz="0 -0.002 -0.0975" rpy="3.121082709450347 0 0"/>
      <geometry><capsule radius="0.015" length="0.1950410213262841"/></geometry>
    </collision>
  </link>
  <joint name="hind_right_knee_rotor_mount" type="fixed">
    <parent link="hind_right_thigh"/>
    <child link="hind_right_knee_rotor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="hind_right_knee_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="33e-6" ixy="0" ixz="0" iyy="63e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <!-- The newer public model's foot location. -->
  <joint name="hind_right_foot_fixed" type="fixed">
    <parent link="hind_right_shank"/>
    <child link="hind_right_foot"/>
    <origin xyz="0 -0.004 -0.195" rpy="0 0 0"/>
  </joint>
  <link name="hind_right_foot">
    <collision name="hind_right_foot_sphere">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>

  <!-- ============================== hind left leg ============================== -->
  <joint name="hind_left_abad" type="revolute">
    <parent link="body"/>
    <child link="hind_left_abad_link"/>
    <origin xyz="-0.19 0.049 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="18.0" velocity="40.0"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="hind_left_abad_link">
    <inertial>
      <origin xyz="0 0.036 0" rpy="0 0 0"/>
      <mass value="0.54"/>
      <inertia ixx="381e-6" ixy="5.8e-05" ixz="0.45e-6" iyy="560e-6" iyz="9.5e-07" izz="444e-6"/>
    </inertial>
  </link>
  <joint name="hind_left_abad_rotor_mount" type="fixed">
    <parent link="body"/>
    <child link="hind_left_abad_rotor"/>
    <origin xyz="-0.19 0.049 0" rpy="0 0 0"/>
  </joint>
  <link name="hind_left_abad_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="63e-6" ixy="0" ixz="0" iyy="33e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <joint name="hind_left_hip" type="revolute">
    <parent link="hind_left_abad_link"/>
    <child link="hind_left_thigh"/>
    <origin xyz="0 0.062 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="18.0" velocity="40.0"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="hind_left_thigh">
    <inertial>
      <origin xyz="0 0.016 -0.02" rpy="0 0 0"/>
      <mass value="0.634"/>
      <!-- Data sheet: ixy = +-245e-6, dropped as for Pat (triangle inequality; codegen/README.md). -->
      <inertia ixx="1983e-6" ixy="0" ixz="13e-6" iyy="2103e-6" iyz="1.5e-06" izz="408e-6"/>
    </inertial>
    <collision name="hind_left_thigh_capsule">
      <origin xyz="0 0 -0.1045" rpy="3.141592653589793 0 0"/>
      <geometry><capsule radius="0.02" length="0.209"/></geometry>
    </collision>
  </link>
  <joint name="hind_left_hip_rotor_mount" type="fixed">
    <parent link="hind_left_abad_link"/>
    <child link="hind_left_hip_rotor"/>
    <origin xyz="0 0.062 0" rpy="0 0 0"/>
  </joint>
  <link name="hind_left_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="33e-6" ixy="0" ixz="0" iyy="63e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <joint name="hind_left_knee" type="revolute">
    <parent link="hind_left_thigh"/>
    <child link="hind_left_shank"/>
    <origin xyz="0 0 -0.209" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.8" effort="27.99" velocity="25.72"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="hind_left_shank">
    <inertial>
      <origin xyz="0 0 -0.061" rpy="0 0 0"/>
      <mass value="0.064"/>
      <inertia ixx="245e-6" ixy="0" ixz="0" iyy="248e-6" iyz="0" izz="6e-6"/>
    </inertial>
    <!-- Knee to foot. -->
    <collision name="hind_left_shank_capsule">
      <origin xyz="0 0.002 -0.0975" rpy="-3.121082709450347 0 0"/>
      <geometry><capsule radius="0.015" length="0.1950410213262841"/></geometry>
    </collision>
  </link>
  <joint name="hind_left_knee_rotor_mount" type="fixed">
    <parent link="hind_left_thigh"/>
    <child link="hind_left_knee_rotor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="hind_left_knee_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="33e-6" ixy="0" ixz="0" iyy="63e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <!-- The newer public model's foot location. -->
  <joint name="hind_left_foot_fixed" type="fixed">
    <parent link="hind_left_shank"/>
    <child link="hind_left_foot"/>
    <origin xyz="0 0.004 -0.195" rpy="0 0 0"/>
  </joint>
  <link name="hind_left_foot">
    <collision name="hind_left_foot_sphere">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>

  <!-- ============================== transmissions ============================== -->
  <transmission name="front_right_abad_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="front_right_abad"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="front_right_abad_motor">
      <mechanicalReduction>6</mechanicalReduction>
      <actuatorReduction>6</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>MiniCheetah-6:1</model>
    </actuator>
  </transmission>
  <transmission name="front_right_hip_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="front_right_hip"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="front_right_hip_motor">
      <mechanicalReduction>6</mechanicalReduction>
      <actuatorReduction>6</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>MiniCheetah-6:1</model>
    </actuator>
  </transmission>
  <transmission name="front_right_knee_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="front_right_knee"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="front_right_knee_motor">
      <mechanicalReduction>9.33</mechanicalReduction>
      <actuatorReduction>6</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>MiniCheetah-6:1</model>
    </actuator>
  </transmission>
  <transmission name="front_left_abad_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="front_left_abad"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="front_left_abad_motor">
      <mechanicalReduction>6</mechanicalReduction>
      <actuatorReduction>6</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>MiniCheetah-6:1</model>
    </actuator>
  </transmission>
  <transmission name="front_left_hip_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="front_left_hip"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="front_left_hip_motor">
      <mechanicalReduction>6</mechanicalReduction>
      <actuatorReduction>6</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>MiniCheetah-6:1</model>
    </actuator>
  </transmission>
  <transmission name="front_left_knee_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="front_left_knee"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="front_left_knee_motor">
      <mechanicalReduction>9.33</mechanicalReduction>
      <actuatorReduction>6</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>MiniCheetah-6:1</model>
    </actuator>
  </transmission>
  <transmission name="hind_right_abad_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="hind_right_abad"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="hind_right_abad_motor">
      <mechanicalReduction>6</mechanicalReduction>
      <actuatorReduction>6</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>MiniCheetah-6:1</model>
    </actuator>
  </transmission>
  <transmission name="hind_right_hip_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="hind_right_hip"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="hind_right_hip_motor">
      <mechanicalReduction>6</mechanicalReduction>
      <actuatorReduction>6</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>MiniCheetah-6:1</model>
    </actuator>
  </transmission>
  <transmission name="hind_right_knee_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="hind_right_knee"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="hind_right_knee_motor">
      <mechanicalReduction>9.33</mechanicalReduction>
      <actuatorReduction>6</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>MiniCheetah-6:1</model>
    </actuator>
  </transmission>
  <transmission name="hind_left_abad_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="hind_left_abad"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="hind_left_abad_motor">
      <mechanicalReduction>6</mechanicalReduction>
      <actuatorReduction>6</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>MiniCheetah-6:1</model>
    </actuator>
  </transmission>
  <transmission name="hind_left_hip_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="hind_left_hip"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="hind_left_hip_motor">
      <mechanicalReduction>6</mechanicalReduction>
      <actuatorReduction>6</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>MiniCheetah-6:1</model>
    </actuator>
  </transmission>
  <transmission name="hind_left_knee_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="hind_left_knee"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="hind_left_knee_motor">
      <mechanicalReduction>9.33</mechanicalReduction>
      <actuatorReduction>6</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>MiniCheetah-6:1</model>
    </actuator>
  </transmission>

  <foot link="front_right_foot"/>
  <foot link="front_left_foot"/>
  <foot link="hind_right_foot"/>
  <foot link="hind_left_foot"/>
</robot>
