<mujoco model="bad">
  <compiler angle="radian" inertiafromgeom="false"/>
  <worldbody>
    <body name="torso">
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <joint name="abdomen_z" type="hinge" axis="0 0 1"/>
      <joint name="abdomen_y" type="hinge" axis="0 1 0"/>
    </body>
  </worldbody>
</mujoco>
