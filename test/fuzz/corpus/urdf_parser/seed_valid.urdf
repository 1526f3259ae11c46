<?xml version="1.0"?>
<!-- A malformed-URDF case for test_model_codegen_errors. -->
<robot name="case">
  <link name="base">
    <inertial><origin xyz="0 0 0"/><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="leg">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial>
  </link>
  <joint name="hip" type="revolute">
    <parent link="base"/><child link="leg"/>
    <origin xyz="0 0.1 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="10"/>
  </joint>
  <joint name="foot_fixed" type="fixed"><parent link="leg"/><child link="foot"/><origin xyz="0 0 -0.2"/></joint>
  <link name="foot"/>
  <transmission name="hip_transmission">
    <joint name="hip"/>
    <actuator name="hip_motor">
      <mechanicalReduction>9</mechanicalReduction><actuatorReduction>9</actuatorReduction>
      <rotorInertia>63e-6</rotorInertia><model>AK80-9</model>
    </actuator>
  </transmission>
  <foot link="foot"/>
</robot>
