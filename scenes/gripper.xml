<!--
  Three-finger gripper in the spirit of the Robotiq 3-finger: finger A opposes fingers B and C,
  three phalanges each. A body tree to include inside the flange body (lwr_link7); its
  defaults, joint coupling and the single actuator "gripper" are in gripper_defs.xml, to be
  included at the top level.

  Frame: gripper_base = flange frame; z is the approach axis (out of the palm). Palm face at
  z = 0.092. Fingers swing in the x-z plane. All finger joints follow the proximal joint of A
  (q): proximal q, medial -q/2, distal -q/2, so the distal pads stay parallel to z and squeeze
  flat: a parallel pinch, not an adaptive wrap. q = -0.4 fully open (pad gap about 0.13 m),
  q = 0 pads 0.07 m apart, q = 0.9 closed. A 4 cm object is held at about q = 0.2.
  Site "tcp": midway between the distal pads, z as the flange.

  Finger A sits at +x; B and C at -x are turned half a turn about z, so all three share one
  local layout (pads on local -x, closing about local -y). B and C sit at y = +-0.02, their pads
  covering |y| = 0.007..0.033: any object wider than 1.4 cm meets both (a cylinder on the pads'
  inner edges, a V that centres it). At y = +-0.035 the 4 cm cylinder fitted between B and C and
  was squeezed out whenever the tcp was a few mm off its axis.
-->
<mujoco>
  <body name="gripper_base" childclass="gripper">
    <inertial pos="0 0 0.05" mass="1.1" diaginertia="0.0025 0.0022 0.0025"/>
    <geom name="gripper_adapter" class="gripper_metal" type="cylinder" size="0.04 0.006" pos="0 0 0.006"/>
    <geom name="gripper_palm" type="box" size="0.07 0.06 0.04" pos="0 0 0.052"/>
    <geom name="gripper_palm_face" class="gripper_dark" type="box" size="0.065 0.055 0.002" pos="0 0 0.093"/>
    <site name="tcp" pos="0 0 0.2" size="0.008"/>
    <body name="gripper_a_prox" pos="0.05 0 0.094" quat="1 0 0 0">
      <joint name="gripper_a_1" class="gripper_prox"/>
      <inertial pos="0 0 0.0275" mass="0.05" diaginertia="0.000015 0.000015 0.000005"/>
      <geom name="gripper_a_knuckle" class="gripper_dark" type="cylinder" size="0.012 0.016" quat="0.707107 0.707107 0 0"/>
      <geom name="gripper_a_prox" type="box" size="0.011 0.014 0.0275" pos="0 0 0.0275"/>
      <body name="gripper_a_med" pos="0 0 0.055">
        <joint name="gripper_a_2" class="gripper_tip"/>
        <inertial pos="0 0 0.019" mass="0.04" diaginertia="0.000008 0.000008 0.000003"/>
        <geom name="gripper_a_med" type="box" size="0.01 0.014 0.019" pos="0 0 0.019"/>
        <geom name="gripper_a_med_pad" class="gripper_pad" type="box" size="0.003 0.013 0.016" pos="-0.013 0 0.019"/>
        <body name="gripper_a_dist" pos="0 0 0.038">
          <joint name="gripper_a_3" class="gripper_tip"/>
          <inertial pos="0 0 0.017" mass="0.03" diaginertia="0.000005 0.000005 0.000002"/>
          <geom name="gripper_a_dist" type="box" size="0.009 0.014 0.017" pos="0 0 0.017"/>
          <geom name="gripper_a_dist_pad" class="gripper_pad" type="box" size="0.003 0.013 0.016" pos="-0.012 0 0.017"/>
          <geom name="gripper_a_tip" class="gripper_dark" type="cylinder" size="0.009 0.014" pos="0 0 0.034" quat="0.707107 0.707107 0 0"/>
        </body>
      </body>
    </body>
    <body name="gripper_b_prox" pos="-0.05 0.02 0.094" quat="0 0 0 1">
      <joint name="gripper_b_1" class="gripper_prox"/>
      <inertial pos="0 0 0.0275" mass="0.05" diaginertia="0.000015 0.000015 0.000005"/>
      <geom name="gripper_b_knuckle" class="gripper_dark" type="cylinder" size="0.012 0.016" quat="0.707107 0.707107 0 0"/>
      <geom name="gripper_b_prox" type="box" size="0.011 0.014 0.0275" pos="0 0 0.0275"/>
      <body name="gripper_b_med" pos="0 0 0.055">
        <joint name="gripper_b_2" class="gripper_tip"/>
        <inertial pos="0 0 0.019" mass="0.04" diaginertia="0.000008 0.000008 0.000003"/>
        <geom name="gripper_b_med" type="box" size="0.01 0.014 0.019" pos="0 0 0.019"/>
        <geom name="gripper_b_med_pad" class="gripper_pad" type="box" size="0.003 0.013 0.016" pos="-0.013 0 0.019"/>
        <body name="gripper_b_dist" pos="0 0 0.038">
          <joint name="gripper_b_3" class="gripper_tip"/>
          <inertial pos="0 0 0.017" mass="0.03" diaginertia="0.000005 0.000005 0.000002"/>
          <geom name="gripper_b_dist" type="box" size="0.009 0.014 0.017" pos="0 0 0.017"/>
          <geom name="gripper_b_dist_pad" class="gripper_pad" type="box" size="0.003 0.013 0.016" pos="-0.012 0 0.017"/>
          <geom name="gripper_b_tip" class="gripper_dark" type="cylinder" size="0.009 0.014" pos="0 0 0.034" quat="0.707107 0.707107 0 0"/>
        </body>
      </body>
    </body>
    <body name="gripper_c_prox" pos="-0.05 -0.02 0.094" quat="0 0 0 1">
      <joint name="gripper_c_1" class="gripper_prox"/>
      <inertial pos="0 0 0.0275" mass="0.05" diaginertia="0.000015 0.000015 0.000005"/>
      <geom name="gripper_c_knuckle" class="gripper_dark" type="cylinder" size="0.012 0.016" quat="0.707107 0.707107 0 0"/>
      <geom name="gripper_c_prox" type="box" size="0.011 0.014 0.0275" pos="0 0 0.0275"/>
      <body name="gripper_c_med" pos="0 0 0.055">
        <joint name="gripper_c_2" class="gripper_tip"/>
        <inertial pos="0 0 0.019" mass="0.04" diaginertia="0.000008 0.000008 0.000003"/>
        <geom name="gripper_c_med" type="box" size="0.01 0.014 0.019" pos="0 0 0.019"/>
        <geom name="gripper_c_med_pad" class="gripper_pad" type="box" size="0.003 0.013 0.016" pos="-0.013 0 0.019"/>
        <body name="gripper_c_dist" pos="0 0 0.038">
          <joint name="gripper_c_3" class="gripper_tip"/>
          <inertial pos="0 0 0.017" mass="0.03" diaginertia="0.000005 0.000005 0.000002"/>
          <geom name="gripper_c_dist" type="box" size="0.009 0.014 0.017" pos="0 0 0.017"/>
          <geom name="gripper_c_dist_pad" class="gripper_pad" type="box" size="0.003 0.013 0.016" pos="-0.012 0 0.017"/>
          <geom name="gripper_c_tip" class="gripper_dark" type="cylinder" size="0.009 0.014" pos="0 0 0.034" quat="0.707107 0.707107 0 0"/>
        </body>
      </body>
    </body>
  </body>
</mujoco>
