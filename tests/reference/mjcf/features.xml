<!-- Written for rudy's tests (no outside source): every MJCF feature rudy's
     reader takes that humanoid.xml does not use. -->
<mujoco model="features">
  <compiler angle="radian" eulerseq="zYx"/>
  <option gravity="0.5 -1 -9.5"/>
  <default>
    <joint damping="0.3" armature="0.02"/>
    <geom density="700"/>
    <default class="springy">
      <joint stiffness="4" springref="0.2"/>
      <default class="stiffer">
        <joint stiffness="9" damping="0.1"/>
      </default>
    </default>
    <default class="heavy">
      <geom density="2500" type="box"/>
    </default>
  </default>
  <worldbody>
    <body name="cart" pos="0.1 0.2 1.0" euler="0.3 -0.2 0.5">
      <joint name="slide" type="slide" axis="1 1 0" class="springy"/>
      <geom type="box" size="0.2 0.1 0.05"/>
      <body name="arm" pos="0.2 0 0" axisangle="0 1 1 0.7" childclass="heavy">
        <joint name="hinge_a" axis="0 0 1" pos="0 0 0.05" class="stiffer"/>
        <joint name="hinge_b" axis="1 -1 0.5" pos="0.1 0 0"/>
        <geom fromto="0 0 0 0.4 0.1 0" size="0.03 0.04"/>
        <geom type="ellipsoid" size="0.05 0.08 0.1" pos="0.4 0.1 0" quat="0.9 0.1 -0.3 0.2"/>
        <body name="fixed_weight" pos="0.4 0.1 0" xyaxes="0 1 0 -1 0 1">
          <geom type="cylinder" fromto="0 0 0 0 0.1 0.2" size="0.04" mass="0.7"/>
        </body>
        <body name="tip" pos="0.45 0.1 0" zaxis="1 2 3">
          <joint name="hinge_c" axis="0 1 0" damping="0.05" armature="0"/>
          <inertial pos="0.1 0.02 -0.03" mass="0.9" fullinertia="0.02 0.03 0.025 0.001 -0.002 0.003"/>
          <geom type="sphere" size="0.05"/>
        </body>
      </body>
    </body>
    <body name="drone" pos="0 1 2" quat="0.7 0.1 0.7 0.1">
      <freejoint name="drone_root"/>
      <inertial pos="0.01 0.02 0.03" quat="0.8 0.2 0.4 -0.1" mass="1.5" diaginertia="0.03 0.04 0.05"/>
      <body name="rotor" pos="0.1 0 0.05">
        <joint name="spin" type="hinge" axis="0 0 1" damping="0.01"/>
        <geom type="cylinder" size="0.06 0.01"/>
      </body>
    </body>
  </worldbody>
</mujoco>
