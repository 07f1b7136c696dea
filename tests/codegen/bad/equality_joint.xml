<mujoco model="bad">
  <compiler angle="radian" inertiafromgeom="false"/>
  <worldbody>
    <body name="a">
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <joint name="ja" type="hinge"/>
      <body name="b">
        <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
        <joint name="jb" type="hinge"/>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint name="coupling" joint1="ja" joint2="jb" polycoef="0 2 0 0 0"/>
  </equality>
</mujoco>
