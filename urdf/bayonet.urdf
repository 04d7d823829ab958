<?xml version="1.0"?>
<!-- bayonet cap: a quarter turn about the post, then up -->
<robot name="bayonet">
  <link name="base">
    <collision>
      <geometry><mesh filename="package://meshes/bayonet/base.obj"/></geometry>
    </collision>
  </link>
  <link name="cap">
    <collision>
      <geometry><mesh filename="package://meshes/bayonet/cap.obj"/></geometry>
    </collision>
  </link>
  <joint name="base_cap" type="fixed">
    <parent link="base"/>
    <child link="cap"/>
  </joint>
</robot>
