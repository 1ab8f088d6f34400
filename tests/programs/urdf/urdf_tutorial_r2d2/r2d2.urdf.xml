<robot name="r2d2">

<link name="axis">
  <inertial>
    <mass value="1"/>
    <inertia ixx="100" ixy="0" ixz="0" iyy="100" iyz="0" izz="100"/>
    <origin/>
  </inertial>

  <visual>
    <origin xyz="0 0 0" rpy="1.57 0 0"/>
    <geometry>
      <cylinder radius="0.01" length=".5"/>
    </geometry>
    <material name="gray">
      <color rgba=".2 .2 .2 1"/>
    </material>
  </visual>
</link>

<link name="leg1"/>
<joint name="leg1connect" type="fixed">
  <origin xyz="0.22 0 .25"/>
  <parent link="axis"/>
  <child link="leg1"/>
</joint>

<link name="leg2"/>
<joint name="leg2connect" type="fixed">
  <origin xyz="-0.22 0 .25"/>
  <parent link="axis"/>
  <child link="leg2"/>
</joint>

<link name="body"/>
<joint name="tilt" type="revolute">
  <parent link="axis"/>
  <child link="body"/>
  <origin xyz="0 0 0" rpy="0 0 0"/>
  <axis xyz="1 0 0"/>
  <limit upper="0" lower="-.5" effort="10" velocity="10"/>
</joint>

<link name="head"/>
<joint name="swivel" type="continuous">
  <origin xyz="0 0 0.3"/>
  <parent link="body"/>
  <child link="head"/>
  <axis xyz="0 0 1"/>
</joint>

<link name="rod"/>
<joint name="periscope" type="prismatic">
  <origin xyz="-.12 .12 .15"/>
  <parent link="head"/>
  <child link="rod"/>
  <limit upper=".25" lower="0" effort="10" velocity="10"/>
</joint>

<link name="box"/>
<joint name="boxconnect" type="fixed">
  <origin xyz="0 0 0.05"/>
  <parent link="rod"/>
  <child link="box"/>
</joint>

</robot>
