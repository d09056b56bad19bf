<?xml version="1.0"?>
<!--
  Differential-drive search robot for bullet-search (measured facts: PYBULLET-NOTES.md).

  Frame of base_link: origin on the wheel axle, x forward, y to the left, z up; the robot rests
  with base_link at z = 0.04 m (the wheel radius) above the ground.
  - chassis: cylinder r = 0.15 m, length 0.08 m, 2 kg, from 0.03 m to 0.11 m above the ground;
  - two continuous wheel joints about y, track 0.32 m; wheels r = 0.04 m, 0.2 kg, SPHERE collision
    shapes (URDF cylinders become convex hulls that bump), friction 1.0;
  - two caster spheres (front and back) whose lowest point is 2 mm above the wheels' contact
    plane, and the whole base link is frictionless, so the casters never carry the weight that
    the wheels need for traction; the robot rests on one caster, tilted under 1 degree (the
    notes' 3 mm tilts it 1.4 degrees and drives no truer);
  - inertia as written here: load with URDF_USE_INERTIA_FROM_FILE (otherwise PyBullet
    recomputes it from the collision shapes' bounding boxes);
  - the lidar head (visual only, no collision) at 0.25 m above the ground, above every robot body,
    so lidar rays never start inside or hit a robot.
-->
<robot name="search_robot">
  <material name="chassis_blue"><color rgba="0.15 0.35 0.85 1"/></material>
  <material name="wheel_black"><color rgba="0.1 0.1 0.1 1"/></material>
  <material name="lidar_grey"><color rgba="0.6 0.6 0.6 1"/></material>
  <material name="nose_yellow"><color rgba="0.95 0.8 0.1 1"/></material>

  <link name="base_link">
    <contact>
      <lateral_friction value="0.0"/>
      <rolling_friction value="0.0"/>
      <spinning_friction value="0.0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="2.0"/>
      <!-- solid cylinder: ixx = iyy = m (3 r^2 + h^2) / 12, izz = m r^2 / 2 -->
      <inertia ixx="0.012317" ixy="0" ixz="0" iyy="0.012317" iyz="0" izz="0.0225"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.15" length="0.08"/></geometry>
      <material name="chassis_blue"/>
    </visual>
    <visual>
      <origin xyz="0.11 0 0.075" rpy="0 0 0"/>
      <geometry><box size="0.06 0.04 0.01"/></geometry>
      <material name="nose_yellow"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.12"/></geometry>
      <material name="lidar_grey"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.21" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.03"/></geometry>
      <material name="lidar_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.15" length="0.08"/></geometry>
    </collision>
    <!-- casters: sphere r = 0.015 m, centre 0.017 m above the ground (lowest point 2 mm up) -->
    <collision>
      <origin xyz="0.12 0 -0.023" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.12 0 -0.023" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
  </link>

  <link name="left_wheel">
    <contact>
      <lateral_friction value="1.0"/>
      <rolling_friction value="0.0"/>
      <spinning_friction value="0.0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <!-- solid sphere: 2/5 m r^2 -->
      <inertia ixx="0.000128" ixy="0" ixz="0" iyy="0.000128" iyz="0" izz="0.000128"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>

  <link name="right_wheel">
    <contact>
      <lateral_friction value="1.0"/>
      <rolling_friction value="0.0"/>
      <spinning_friction value="0.0"/>
    </contact>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.000128" ixy="0" ixz="0" iyy="0.000128" iyz="0" izz="0.000128"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>

  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.16 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.16 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
</robot>
