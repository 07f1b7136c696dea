<mujoco model="bad">
  <compiler angle="radian" inertiafromgeom="false"/>
  <worldbody>
    <body name="a">
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <joint name="ja" type="hinge"/>
    </body>
    <body name="b" pos="1 0 0">
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <freejoint name="floating"/>
    </body>
  </worldbody>
</mujoco>
