<?xml version="1.0"?>
<!-- flashlight of Sanderson, Zhang & Homem de Mello (1989): receptacle, stick, cap, handle -->
<robot name="flashlight">
  <link name="receptacle">
    <collision>
      <geometry><mesh filename="package://meshes/flashlight/receptacle.obj"/></geometry>
    </collision>
  </link>
  <link name="stick">
    <collision>
      <geometry><mesh filename="package://meshes/flashlight/stick.obj"/></geometry>
    </collision>
  </link>
  <joint name="receptacle_stick" type="fixed">
    <parent link="receptacle"/>
    <child link="stick"/>
  </joint>
  <link name="cap">
    <collision>
      <geometry><mesh filename="package://meshes/flashlight/cap.obj"/></geometry>
    </collision>
  </link>
  <joint name="receptacle_cap" type="fixed">
    <parent link="receptacle"/>
    <child link="cap"/>
  </joint>
  <link name="handle">
    <collision>
      <geometry><mesh filename="package://meshes/flashlight/handle.obj"/></geometry>
    </collision>
  </link>
  <joint name="receptacle_handle" type="fixed">
    <parent link="receptacle"/>
    <child link="handle"/>
  </joint>
</robot>
