<?xml version="1.0"?>
<!-- T-peg in a stepped hole: one free direction, +z -->
<robot name="t_peg">
  <link name="block">
    <collision>
      <geometry><mesh filename="package://meshes/t_peg/block.obj"/></geometry>
    </collision>
  </link>
  <link name="t_peg">
    <collision>
      <geometry><mesh filename="package://meshes/t_peg/t_peg.obj"/></geometry>
    </collision>
  </link>
  <joint name="block_t_peg" type="fixed">
    <parent link="block"/>
    <child link="t_peg"/>
  </joint>
</robot>
