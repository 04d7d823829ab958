<?xml version="1.0"?>
<!-- bolted stack: base, 3 plates, 4 bolts, 4 nuts; meshes in mm, placed in m -->
<robot name="stack">
  <link name="base">
    <collision><geometry><mesh filename="package://meshes/stack/base.obj" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="plate1">
    <collision><geometry><mesh filename="package://meshes/stack/plate.obj" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <joint name="base_plate1" type="fixed">
    <parent link="base"/>
    <child link="plate1"/>
    <origin xyz="0.0 0.0 0.015" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="plate2">
    <collision><geometry><mesh filename="package://meshes/stack/plate.obj" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <joint name="base_plate2" type="fixed">
    <parent link="base"/>
    <child link="plate2"/>
    <origin xyz="0.0 0.0 0.025" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="plate3">
    <collision><geometry><mesh filename="package://meshes/stack/plate.obj" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <joint name="base_plate3" type="fixed">
    <parent link="base"/>
    <child link="plate3"/>
    <origin xyz="0.0 0.0 0.035" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="bolt1">
    <collision><geometry><mesh filename="package://meshes/stack/bolt.obj" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <joint name="base_bolt1" type="fixed">
    <parent link="base"/>
    <child link="bolt1"/>
    <origin xyz="0.02 0.02 -0.008" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="nut1">
    <collision><geometry><mesh filename="package://meshes/stack/nut.obj" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <joint name="base_nut1" type="fixed">
    <parent link="base"/>
    <child link="nut1"/>
    <origin xyz="0.02 0.02 -0.008" rpy="0.0 0.0 1.5707963267948966"/>
  </joint>
  <link name="bolt2">
    <collision><geometry><mesh filename="package://meshes/stack/bolt.obj" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <joint name="base_bolt2" type="fixed">
    <parent link="base"/>
    <child link="bolt2"/>
    <origin xyz="0.08 0.02 -0.008" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="nut2">
    <collision><geometry><mesh filename="package://meshes/stack/nut.obj" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <joint name="base_nut2" type="fixed">
    <parent link="base"/>
    <child link="nut2"/>
    <origin xyz="0.08 0.02 -0.008" rpy="0.0 0.0 1.5707963267948966"/>
  </joint>
  <link name="bolt3">
    <collision><geometry><mesh filename="package://meshes/stack/bolt.obj" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <joint name="base_bolt3" type="fixed">
    <parent link="base"/>
    <child link="bolt3"/>
    <origin xyz="0.02 0.08 -0.008" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="nut3">
    <collision><geometry><mesh filename="package://meshes/stack/nut.obj" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <joint name="base_nut3" type="fixed">
    <parent link="base"/>
    <child link="nut3"/>
    <origin xyz="0.02 0.08 -0.008" rpy="0.0 0.0 1.5707963267948966"/>
  </joint>
  <link name="bolt4">
    <collision><geometry><mesh filename="package://meshes/stack/bolt.obj" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <joint name="base_bolt4" type="fixed">
    <parent link="base"/>
    <child link="bolt4"/>
    <origin xyz="0.08 0.08 -0.008" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="nut4">
    <collision><geometry><mesh filename="package://meshes/stack/nut.obj" scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <joint name="base_nut4" type="fixed">
    <parent link="base"/>
    <child link="nut4"/>
    <origin xyz="0.08 0.08 -0.008" rpy="0.0 0.0 1.5707963267948966"/>
  </joint>
</robot>
