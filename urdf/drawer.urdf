<?xml version="1.0"?>
<!-- drawer behind a front lip: up, then out (two translations) -->
<robot name="drawer">
  <link name="cabinet">
    <collision>
      <geometry><mesh filename="package://meshes/drawer/cabinet.obj"/></geometry>
    </collision>
  </link>
  <link name="drawer">
    <collision>
      <geometry><mesh filename="package://meshes/drawer/drawer.obj"/></geometry>
    </collision>
  </link>
  <joint name="cabinet_drawer" type="fixed">
    <parent link="cabinet"/>
    <child link="drawer"/>
  </joint>
</robot>
