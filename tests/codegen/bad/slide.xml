<mujoco model="bad">
  <compiler angle="radian" inertiafromgeom="false"/>
  <worldbody>
    <body name="a">
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <joint name="rail" type="slide" axis="1 0 0"/>
    </body>
  </worldbody>
</mujoco>
