<?xml version="1.0"?>
<!-- a key in a warded lock: a quarter turn, its bit under the keyhole's slot, then out -->
<robot name="lock">
  <link name="lock">
    <collision>
      <geometry><mesh filename="package://meshes/lock/lock.obj"/></geometry>
    </collision>
  </link>
  <link name="key">
    <collision>
      <geometry><mesh filename="package://meshes/lock/key.obj"/></geometry>
    </collision>
  </link>
  <joint name="lock_key" type="fixed">
    <parent link="lock"/>
    <child link="key"/>
  </joint>
</robot>
