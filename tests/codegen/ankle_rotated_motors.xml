<!-- ankle.xml with both motor bodies turned 90 degrees about z and their hinges written about the
     body x axis (the same physical axes as ankle.xml's), the crank tips, rods and inertias
     re-expressed in the turned frames: the motors become axis-typed joints (JointRevoluteX) in
     rotated bodies, which the Ankle2RSS1U template (motors unrotated in the shank) cannot
     represent, so the generator names no template for it (generic closures only). -->
<mujoco model="ankle_rotated_motors">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="shank" pos="0 0 0.6">
      <inertial pos="0 0 -0.15" mass="2" diaginertia="0.02 0.02 0.003"/>
      <body name="ankle_pitch" pos="0 0 -0.35">
        <inertial pos="0 0 0" mass="0.1" diaginertia="2e-5 2e-5 2e-5"/>
        <joint name="ankle_pitch" type="hinge" axis="0 1 0" range="-0.8 0.5" limited="true"/>
        <body name="ankle_roll" pos="0 0 0">
          <inertial pos="0.03 0 -0.04" mass="1.1" fullinertia="0.001 0.004 0.0045 0 0.0002 0"/>
          <joint name="ankle_roll" type="hinge" axis="1 0 0" range="-0.4 0.4" limited="true"/>
          <site name="sole_0" pos="0.13 0.05 -0.06"/>
          <site name="sole_1" pos="0.13 -0.05 -0.06"/>
          <site name="sole_2" pos="-0.07 -0.05 -0.06"/>
          <site name="sole_3" pos="-0.07 0.05 -0.06"/>
        </body>
      </body>
      <body name="motor_a" pos="0.01 0.04 -0.05" quat="0.7071067811865476 0 0 0.7071067811865476">
        <inertial pos="0.005 0.02 0" mass="0.06" diaginertia="1e-6 1.2e-5 1.2e-5"/>
        <joint name="motor_a" type="hinge" axis="1 0 0" range="-1.2 1.2" limited="true"/>
        <body name="rod_a" pos="0.01 0.045 0">
          <inertial pos="-0.0025 0.0025 -0.1575" mass="0.04" diaginertia="3e-4 3e-4 2e-6"/>
          <joint name="rod_a" type="ball"/>
        </body>
      </body>
      <body name="motor_b" pos="0 -0.045 -0.15" quat="0.7071067811865476 0 0 0.7071067811865476">
        <inertial pos="0 0.025 0.005" mass="0.05" diaginertia="1e-6 1.2e-5 1.2e-5"/>
        <joint name="motor_b" type="hinge" axis="1 0 0" range="-1.4 1.4" limited="true"/>
        <body name="rod_b" pos="-0.008 0.05 0.01">
          <inertial pos="0.0115 0 -0.1175" mass="0.05" diaginertia="2e-4 2e-4 2e-6"/>
          <joint name="rod_b" type="ball"/>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="rod_a_foot" body1="rod_a" body2="ankle_roll" anchor="-0.005 0.005 -0.315"/>
    <connect name="rod_b_foot" body1="rod_b" body2="ankle_roll" anchor="0.023 0 -0.235"/>
  </equality>
  <actuator>
    <motor name="motor_a" joint="motor_a" ctrllimited="true" ctrlrange="-40 40"/>
    <motor name="motor_b" joint="motor_b" gear="1.5" ctrllimited="true" ctrlrange="-30 30"/>
  </actuator>
</mujoco>
