<?xml version="1.0"?>
<!-- The planar four-bar of fourbar.xml as a URDF (read by MuJoCo's own URDF importer); URDF has no
     loops, so the closure at C is in fourbar_urdf_loops.txt (docs/model.md). -->
<robot name="fourbar_urdf">
  <link name="ground">
    <inertial><origin xyz="0 0 0"/><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="crank">
    <inertial><origin xyz="0.03 0 0.04"/><mass value="0.2"/><inertia ixx="1e-4" iyy="2e-4" izz="1.5e-4" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="coupler">
    <inertial><origin xyz="0.1 0 0.05"/><mass value="0.3"/><inertia ixx="3e-4" iyy="5e-4" izz="4e-4" ixy="0" ixz="1e-5" iyz="0"/></inertial>
  </link>
  <link name="rocker">
    <inertial><origin xyz="-0.02 0 0.1"/><mass value="0.25"/><inertia ixx="4e-4" iyy="4e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="crank" type="revolute">
    <parent link="ground"/><child link="crank"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="5"/>
  </joint>
  <joint name="coupler" type="continuous">
    <parent link="crank"/><child link="coupler"/><origin xyz="0.054030230586813977 0 0.084147098480789650"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="rocker" type="continuous">
    <parent link="ground"/><child link="rocker"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
  </joint>
</robot>
