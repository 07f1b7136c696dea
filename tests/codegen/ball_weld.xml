<!-- A ball joint and a hinge chain closed by a weld: base - a (ball) - b (hinge y) - c (hinge z),
     base - d (hinge x, actuated) - e (hinge x, joint off the body origin); c and e coincide at qpos0
     and are welded (6 rows, one DoF left). -->
<mujoco model="ball_weld">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0.5 -0.3 -9.81"/>
  <worldbody>
    <body name="base" pos="0 0 0.3">
      <inertial pos="0 0 0" mass="3" diaginertia="0.03 0.03 0.03"/>
      <body name="a" pos="0 0 0">
        <inertial pos="0.15 0 0.1" mass="0.4" fullinertia="2e-3 3e-3 2.5e-3 1e-4 -2e-4 3e-4"/>
        <joint name="a" type="ball"/>
        <body name="b" pos="0.3 0 0.2" quat="0.96 0.1 0.2 0.1">
          <inertial pos="0.1 0.02 -0.1" mass="0.3" diaginertia="1e-3 2e-3 1.5e-3"/>
          <joint name="b" type="hinge" axis="0 1 0"/>
          <body name="c" pos="0.3 0 -0.2">
            <inertial pos="0.02 0.01 0" mass="0.2" diaginertia="2e-4 3e-4 1e-4"/>
            <joint name="c" type="hinge" axis="0 0 1"/>
            <site name="tool" pos="0.05 0 0" quat="0.7071067811865476 0 0.7071067811865476 0"/>
          </body>
        </body>
      </body>
      <body name="d" pos="0.6 0.3 0.1">
        <inertial pos="0 -0.1 0" mass="0.5" diaginertia="2e-3 1e-3 2e-3"/>
        <joint name="d" type="hinge" axis="1 0 0" range="-1 1" limited="true"/>
        <body name="e" pos="0 -0.3 -0.1">
          <inertial pos="0 0.05 0" mass="0.2" diaginertia="3e-4 1e-4 3e-4"/>
          <joint name="e" type="hinge" pos="0 0.1 0" axis="1 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="c_to_e" body1="c" body2="e"/>
  </equality>
  <actuator>
    <motor name="d" joint="d" ctrllimited="true" ctrlrange="-20 20"/>
  </actuator>
</mujoco>
