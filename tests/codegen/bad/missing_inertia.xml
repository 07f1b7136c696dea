<mujoco model="bad">
  <compiler angle="radian" inertiafromgeom="false"/>
  <worldbody>
    <body name="link">
      <joint name="j" type="hinge"/>
    </body>
  </worldbody>
</mujoco>
