<!-- A leg on a fixed pelvis with a parallelogram knee: the knee motor on the thigh turns a crank
     (r = 50 mm) whose coupler drives the shank arm; loop cut at the shank by a <connect>. The hip
     joint is off its body origin and the hip body is turned about z (placement/offset handling). -->
<mujoco model="knee_leg">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="pelvis" pos="0 0 1">
      <inertial pos="0 0 0.1" mass="5" diaginertia="0.05 0.05 0.03"/>
      <body name="thigh" pos="0 0.1 -0.05" quat="0.98877107793604224 0 0 0.14943813247359922">
        <inertial pos="0.01 0 -0.15" mass="4.5" fullinertia="0.06 0.061 0.008 0.001 0 0.002"/>
        <joint name="hip" type="hinge" pos="0 0 0.02" axis="0 1 0" range="-2 0.6" limited="true"/>
        <body name="shank" pos="0 0 -0.4">
          <inertial pos="0 0.01 -0.12" mass="2.6" diaginertia="0.03 0.03 0.004"/>
          <joint name="knee" type="hinge" axis="0 1 0" range="0 2.3" limited="true"/>
          <site name="ankle" pos="0 0 -0.38"/>
          <site name="foot_0" pos="0.12 0.04 -0.42"/>
          <site name="foot_1" pos="0.12 -0.04 -0.42"/>
          <site name="foot_2" pos="-0.06 0.04 -0.42"/>
          <site name="foot_3" pos="-0.06 -0.04 -0.42"/>
        </body>
        <body name="knee_motor" pos="0 0 -0.32">
          <inertial pos="0.0102 0 0.0228" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
          <joint name="knee_motor" type="hinge" axis="0 1 0" range="-0.1 2.4" limited="true"/>
          <body name="knee_coupler" pos="0.020388796 0 0.045655687">
            <inertial pos="0 0 -0.04" mass="0.03" diaginertia="2e-5 2e-5 1e-6"/>
            <joint name="knee_coupler" type="hinge" axis="0 1 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="knee_parallelogram" body1="knee_coupler" body2="shank" anchor="0 0 -0.08"/>
  </equality>
  <actuator>
    <motor name="hip" joint="hip" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="knee_motor" joint="knee_motor" ctrllimited="true" ctrlrange="-300 300" forcelimited="true" forcerange="-200 200"/>
  </actuator>
</mujoco>
