<?xml version="1.0"?>
<!-- square peg in an exact-fit blind hole: free along +z only (a vertex cell) -->
<robot name="peg_in_hole">
  <link name="block">
    <collision>
      <geometry><mesh filename="package://meshes/peg_in_hole/block.obj"/></geometry>
    </collision>
  </link>
  <link name="peg">
    <collision>
      <geometry><mesh filename="package://meshes/peg_in_hole/peg.obj"/></geometry>
    </collision>
  </link>
  <joint name="block_peg" type="fixed">
    <parent link="block"/>
    <child link="peg"/>
  </joint>
</robot>
