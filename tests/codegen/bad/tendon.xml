<mujoco model="bad">
  <compiler angle="radian" inertiafromgeom="false"/>
  <worldbody>
    <body name="a">
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <joint name="ja" type="hinge"/>
      <site name="s1" pos="0 0 0"/>
    </body>
    <site name="s0" pos="0 0 1"/>
  </worldbody>
  <tendon>
    <spatial name="t"><site site="s0"/><site site="s1"/></spatial>
  </tendon>
</mujoco>
