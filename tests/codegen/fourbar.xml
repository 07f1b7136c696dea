<!-- Planar four-bar in the x-z plane (all axes y), fixed base: crank A->B (actuated), coupler B->C,
     rocker D->C; the loop is cut at C by a <connect> (3 rows, 2 independent: planar). -->
<mujoco model="fourbar">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="ground" pos="0 0 0.5">
      <inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
      <body name="crank" pos="0 0 0">
        <inertial pos="0.03 0 0.04" mass="0.2" diaginertia="1e-4 2e-4 1.5e-4"/>
        <joint name="crank" type="hinge" axis="0 1 0" range="-1 1" limited="true"/>
        <body name="coupler" pos="0.054030230586813977 0 0.084147098480789650">
          <inertial pos="0.1 0 0.05" mass="0.3" fullinertia="3e-4 5e-4 4e-4 0 1e-5 0"/>
          <joint name="coupler" type="hinge" axis="0 1 0"/>
          <site name="coupler_mid" pos="0.1 0 0.05"/>
        </body>
      </body>
      <body name="rocker" pos="0.3 0 0">
        <inertial pos="-0.02 0 0.1" mass="0.25" diaginertia="4e-4 4e-4 1e-4"/>
        <joint name="rocker" type="hinge" axis="0 1 0"/>
        <site name="rocker_tip" pos="-0.05 0 0.2" quat="0.9 0 0.4358898943540674 0"/>
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="four_bar_C" body1="coupler" body2="rocker" anchor="0.19596976941318602 0 0.11585290151921035"/>
  </equality>
  <actuator>
    <motor name="crank" joint="crank" gear="2" ctrllimited="true" ctrlrange="-5 4"/>
  </actuator>
</mujoco>
