<?xml version="1.0"?>
<!--
  Pat, the point-foot biped of the paper (Marew et al.), written from the robots' data sheet (docs/robots.md).
  Units SI. Body frame x forward, y left, z up. Leg order: left, then right; per leg abduction (x), hip (y),
  knee (y). Right-leg y offsets and the y-products of inertia are the left ones mirrored.
  Every choice the data sheet leaves open is listed in codegen/README.md ("Pat: choices").

  Extensions read by rmpwbc-codegen (ignored by other URDF tools):
    <collision><geometry><capsule radius="r" length="l"/></geometry></collision>
        a capsule whose segment (length l, caps not included) is centred on the collision origin and runs along
        its z axis: p0 = origin - l/2 z, p1 = origin + l/2 z.
    <transmission> ... <actuator> with <mechanicalReduction> (total rotor-to-joint ratio), <actuatorReduction>
        (the part inside the actuator), <rotorInertia> (kg m^2 about the spin axis) and <model>.
    <foot link="..."/> marks a massless fixed link as a foot, in leg order.
  Rotors are massive fixed links merged into the link that carries them (mass and inertia); their spin inertia
  reflected through the gear (ratio^2 * rotorInertia) goes on the joint's diagonal of the mass matrix.
-->
<robot name="pat">

  <!-- Floating base. 2.49 kg (data sheet: reaches the paper's 5.4 kg total); the public model's inertia
       (for 1.745 kg) is scaled by 2.49 / 1.745. -->
  <link name="body">
    <inertial>
      <origin xyz="0 0 -0.10" rpy="0 0 0"/>
      <mass value="2.49"/>
      <inertia ixx="0.04688905444126075" ixy="0" ixz="0" iyy="0.048016332378223496" iyz="0" izz="0.013070716332378223"/>
    </inertial>
    <collision name="body_box">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.09 0.30"/></geometry>
    </collision>
  </link>

  <!-- ============================== left leg ============================== -->
  <joint name="left_abad" type="revolute">
    <parent link="body"/>
    <child link="left_abad_link"/>
    <origin xyz="-0.047 0.045 -0.06827" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="9.0" velocity="45.0"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="left_abad_link">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.54"/>
      <inertia ixx="439e-6" ixy="0" ixz="0" iyy="759e-6" iyz="0" izz="498e-6"/>
    </inertial>
  </link>
  <!-- The abduction actuator's rotor sits on the body, coaxial with the abduction joint (spin axis x). -->
  <joint name="left_abad_rotor_mount" type="fixed">
    <parent link="body"/>
    <child link="left_abad_rotor"/>
    <origin xyz="-0.047 0.045 -0.06827" rpy="0 0 0"/>
  </joint>
  <link name="left_abad_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="63e-6" ixy="0" ixz="0" iyy="33e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <joint name="left_hip" type="revolute">
    <parent link="left_abad_link"/>
    <child link="left_thigh"/>
    <origin xyz="0.059 0.01525 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="1.8" effort="18.0" velocity="22.5"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="left_thigh">
    <inertial>
      <origin xyz="0 0.016 -0.02" rpy="0 0 0"/>
      <mass value="0.684"/>
      <!-- Data sheet: ixy = +-245e-6, but with it the principal moments (408, 1791, 2295) e-6 violate the
           triangle inequality (no physical body has them); the product ixy is dropped (codegen/README.md). -->
      <inertia ixx="1983e-6" ixy="0" ixz="13e-6" iyy="2103e-6" iyz="1.5e-6" izz="408e-6"/>
    </inertial>
    <collision name="left_thigh_capsule">
      <origin xyz="0.008705 0.05629 -0.1039" rpy="0 3.058005386071973 0"/>
      <geometry><capsule radius="0.02" length="0.20852805111063596"/></geometry>
    </collision>
  </link>
  <!-- The hip actuator's rotor sits on the abduction link, coaxial with the hip (spin axis y). -->
  <joint name="left_hip_rotor_mount" type="fixed">
    <parent link="left_abad_link"/>
    <child link="left_hip_rotor"/>
    <origin xyz="0.059 0.01525 0" rpy="0 0 0"/>
  </joint>
  <link name="left_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="33e-6" ixy="0" ixz="0" iyy="63e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shank"/>
    <origin xyz="0.01741 0.05629 -0.2078" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.6" effort="28.0" velocity="14.46"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="left_shank">
    <inertial>
      <origin xyz="0 0 -0.061" rpy="0 0 0"/>
      <mass value="0.064"/>
      <inertia ixx="245e-6" ixy="0" ixz="0" iyy="248e-6" iyz="0" izz="6e-6"/>
    </inertial>
    <!-- The data sheet's collision segment: knee to (0, -0.004, -0.20) in the left shank frame. -->
    <collision name="left_shank_capsule">
      <origin xyz="0 -0.002 -0.1" rpy="3.1215953196166426 0 0"/>
      <geometry><capsule radius="0.015" length="0.20003999600079983"/></geometry>
    </collision>
  </link>
  <!-- The knee actuator's rotor is carried by the thigh, coaxial with the hip; a timing belt drives the knee. -->
  <joint name="left_knee_rotor_mount" type="fixed">
    <parent link="left_thigh"/>
    <child link="left_knee_rotor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="left_knee_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="33e-6" ixy="0" ixz="0" iyy="63e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <joint name="left_foot_fixed" type="fixed">
    <parent link="left_shank"/>
    <child link="left_foot"/>
    <origin xyz="0 0 -0.23" rpy="0 0 0"/>
  </joint>
  <link name="left_foot">
    <collision name="left_foot_sphere">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>

  <!-- ============================== right leg ============================== -->
  <joint name="right_abad" type="revolute">
    <parent link="body"/>
    <child link="right_abad_link"/>
    <origin xyz="-0.047 -0.045 -0.06827" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="9.0" velocity="45.0"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="right_abad_link">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.54"/>
      <inertia ixx="439e-6" ixy="0" ixz="0" iyy="759e-6" iyz="0" izz="498e-6"/>
    </inertial>
  </link>
  <joint name="right_abad_rotor_mount" type="fixed">
    <parent link="body"/>
    <child link="right_abad_rotor"/>
    <origin xyz="-0.047 -0.045 -0.06827" rpy="0 0 0"/>
  </joint>
  <link name="right_abad_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="63e-6" ixy="0" ixz="0" iyy="33e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <joint name="right_hip" type="revolute">
    <parent link="right_abad_link"/>
    <child link="right_thigh"/>
    <origin xyz="0.059 -0.01525 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="1.8" effort="18.0" velocity="22.5"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="right_thigh">
    <inertial>
      <origin xyz="0 -0.016 -0.02" rpy="0 0 0"/>
      <mass value="0.684"/>
      <!-- Data sheet: ixy = +-245e-6, but with it the principal moments (408, 1791, 2295) e-6 violate the
           triangle inequality (no physical body has them); the product ixy is dropped (codegen/README.md). -->
      <inertia ixx="1983e-6" ixy="0" ixz="13e-6" iyy="2103e-6" iyz="-1.5e-6" izz="408e-6"/>
    </inertial>
    <collision name="right_thigh_capsule">
      <origin xyz="0.008705 -0.05629 -0.1039" rpy="0 3.058005386071973 0"/>
      <geometry><capsule radius="0.02" length="0.20852805111063596"/></geometry>
    </collision>
  </link>
  <joint name="right_hip_rotor_mount" type="fixed">
    <parent link="right_abad_link"/>
    <child link="right_hip_rotor"/>
    <origin xyz="0.059 -0.01525 0" rpy="0 0 0"/>
  </joint>
  <link name="right_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="33e-6" ixy="0" ixz="0" iyy="63e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <joint name="right_knee" type="revolute">
    <parent link="right_thigh"/>
    <child link="right_shank"/>
    <origin xyz="0.01741 -0.05629 -0.2078" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.6" effort="28.0" velocity="14.46"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="right_shank">
    <inertial>
      <origin xyz="0 0 -0.061" rpy="0 0 0"/>
      <mass value="0.064"/>
      <inertia ixx="245e-6" ixy="0" ixz="0" iyy="248e-6" iyz="0" izz="6e-6"/>
    </inertial>
    <!-- The data sheet's collision segment: knee to (0, +0.004, -0.20) in the right shank frame. -->
    <collision name="right_shank_capsule">
      <origin xyz="0 0.002 -0.1" rpy="-3.1215953196166426 0 0"/>
      <geometry><capsule radius="0.015" length="0.20003999600079983"/></geometry>
    </collision>
  </link>
  <joint name="right_knee_rotor_mount" type="fixed">
    <parent link="right_thigh"/>
    <child link="right_knee_rotor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="right_knee_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="33e-6" ixy="0" ixz="0" iyy="63e-6" iyz="0" izz="33e-6"/>
    </inertial>
  </link>

  <joint name="right_foot_fixed" type="fixed">
    <parent link="right_shank"/>
    <child link="right_foot"/>
    <origin xyz="0 0 -0.23" rpy="0 0 0"/>
  </joint>
  <link name="right_foot">
    <collision name="right_foot_sphere">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>

  <!-- ============================== transmissions ============================== -->
  <transmission name="left_abad_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_abad"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_abad_motor">
      <mechanicalReduction>6</mechanicalReduction>
      <actuatorReduction>6</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>AK60-6</model>
    </actuator>
  </transmission>
  <transmission name="left_hip_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_hip"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_hip_motor">
      <mechanicalReduction>9</mechanicalReduction>
      <actuatorReduction>9</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>AK80-9</model>
    </actuator>
  </transmission>
  <!-- Knee: AK80-9 (9:1) through a 14/9 timing belt, 14:1 in total (paper; the public model uses 14.49). -->
  <transmission name="left_knee_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_knee"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_knee_motor">
      <mechanicalReduction>14</mechanicalReduction>
      <actuatorReduction>9</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>AK80-9</model>
    </actuator>
  </transmission>
  <transmission name="right_abad_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_abad"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_abad_motor">
      <mechanicalReduction>6</mechanicalReduction>
      <actuatorReduction>6</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>AK60-6</model>
    </actuator>
  </transmission>
  <transmission name="right_hip_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_hip"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_hip_motor">
      <mechanicalReduction>9</mechanicalReduction>
      <actuatorReduction>9</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>AK80-9</model>
    </actuator>
  </transmission>
  <transmission name="right_knee_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_knee"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_knee_motor">
      <mechanicalReduction>14</mechanicalReduction>
      <actuatorReduction>9</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia>
      <model>AK80-9</model>
    </actuator>
  </transmission>

  <foot link="left_foot"/>
  <foot link="right_foot"/>
</robot>
