<robot name="gripper">
  <link name="base"/>
  <link name="left"/>
  <link name="right"/>
  <link name="lift"/>
  <joint name="left_finger" type="prismatic">
    <parent link="base"/><child link="left"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.01" upper="0.05" effort="1" velocity="1"/>
  </joint>
  <joint name="right_finger" type="prismatic">
    <parent link="base"/><child link="right"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.05" upper="-0.01" effort="1" velocity="1"/>
    <mimic joint="left_finger" multiplier="-1" offset="0"/>
  </joint>
  <joint name="lift_joint" type="revolute">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <parent link="base"/><child link="lift"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
