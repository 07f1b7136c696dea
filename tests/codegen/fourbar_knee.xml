<!-- A one-legged floating-base robot whose knee is driven through a general (non-parallelogram)
     planar four-bar: the knee motor on the thigh, 100 mm above the knee, turns a 60 mm crank; a
     111 mm coupler drives a 40 mm arm of the shank. The knee is a passive serial joint and the
     transmission is not unit and changes with the configuration: crank rate / knee rate = 0.67 at
     the straight knee, 0.56…0.70 over knee angles 0.05…1.45 rad (transmission angles ≥ 49°). Hip and
     ankle are directly driven. Loop cut at the shank by a <connect>; the foot's sole polygon is the
     sites foot_0..3 and its frame the site `sole`. -->
<mujoco model="fourbar_knee">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="pelvis" pos="0 0 0.9">
      <freejoint name="root"/>
      <inertial pos="0 0 0.05" mass="8" diaginertia="0.08 0.07 0.05"/>
      <body name="thigh" pos="0 0 0">
        <inertial pos="0.005 0 -0.17" mass="3" fullinertia="0.03 0.031 0.004 0.0005 0 0.001"/>
        <joint name="hip" type="hinge" axis="0 1 0" range="-1.5 1.0" limited="true"/>
        <body name="shank" pos="0 0 -0.4">
          <inertial pos="0 0.005 -0.15" mass="2" diaginertia="0.02 0.02 0.002"/>
          <joint name="knee" type="hinge" axis="0 1 0" range="0 1.5" limited="true"/>
          <body name="foot" pos="0 0 -0.4">
            <inertial pos="0.02 0 -0.03" mass="0.8" diaginertia="0.002 0.004 0.004"/>
            <joint name="ankle" type="hinge" axis="0 1 0" range="-1.2 1.2" limited="true"/>
            <site name="sole" pos="0.02 0 -0.05"/>
            <site name="foot_0" pos="0.14 0.05 -0.05"/>
            <site name="foot_1" pos="0.14 -0.05 -0.05"/>
            <site name="foot_2" pos="-0.10 0.05 -0.05"/>
            <site name="foot_3" pos="-0.10 -0.05 -0.05"/>
          </body>
        </body>
        <body name="knee_motor" pos="0 0 -0.3">
          <inertial pos="0.02 0 0.01" mass="0.12" diaginertia="2e-5 4e-5 3e-5"/>
          <joint name="knee_motor" type="hinge" axis="0 1 0" range="-0.6 1.5" limited="true"/>
          <body name="knee_coupler" pos="0.05265495371342236 0 0.02876553231625218">
            <inertial pos="-0.009 0 -0.055" mass="0.08" diaginertia="8e-5 8e-5 2e-6"/>
            <joint name="knee_coupler" type="hinge" axis="0 1 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="knee_fourbar" body1="knee_coupler" body2="shank" anchor="-0.01755165123780745 0 -0.10958851077208409"/>
  </equality>
  <actuator>
    <motor name="hip" joint="hip" ctrllimited="true" ctrlrange="-150 150"/>
    <motor name="knee_motor" joint="knee_motor" ctrllimited="true" ctrlrange="-300 300"/>
    <motor name="ankle" joint="ankle" ctrllimited="true" ctrlrange="-80 80"/>
  </actuator>
</mujoco>
