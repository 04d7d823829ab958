<?xml version="1.0"?>
<!-- two interlocked square rings: no plan exists -->
<robot name="rings">
  <link name="ring_a">
    <collision>
      <geometry><mesh filename="package://meshes/rings/ring_a.obj"/></geometry>
    </collision>
  </link>
  <link name="ring_b">
    <collision>
      <geometry><mesh filename="package://meshes/rings/ring_b.obj"/></geometry>
    </collision>
  </link>
  <joint name="ring_a_ring_b" type="fixed">
    <parent link="ring_a"/>
    <child link="ring_b"/>
  </joint>
</robot>
