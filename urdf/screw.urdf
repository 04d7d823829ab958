<?xml version="1.0"?>
<!-- a screw in a tapped hole: unscrewed (pitch 1.5 mm), then up -->
<robot name="screw">
  <link name="block">
    <collision>
      <geometry><mesh filename="package://meshes/screw/block.obj"/></geometry>
    </collision>
  </link>
  <link name="screw">
    <collision>
      <geometry><mesh filename="package://meshes/screw/screw.obj"/></geometry>
    </collision>
  </link>
  <joint name="block_screw" type="fixed">
    <parent link="block"/>
    <child link="screw"/>
  </joint>
</robot>
