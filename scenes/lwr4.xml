<!--
  KUKA LWR4+ arm: everything that is not the body tree. Include at the top level of a scene.

  How the files fit together (MuJoCo 2.2.2 has no <attach>, <frame> or <replicate>):
    - An <include> may stand inside a <body>; its file's <mujoco> children are put there.
    - Nested includes resolve relative to the MAIN file's directory, and a file may be
      included only once per model.
  So a tool cannot be chosen per scene inside one shared body tree: whatever file the last
  link includes is the same for every scene in scenes/. The arm therefore comes in two
  body-tree files, one per tool, included inside the scene's mount body (the scene places
  the arm):
    lwr4_gripper.xml  arm tree, gripper.xml on the flange (grasping)
    lwr4_nozzle.xml   arm tree, nozzle.xml on the flange (spraying)
  Every number that can live outside the tree lives here once: joint axes, ranges, damping,
  armature (default classes lwr_j1..lwr_j7), link looks (classes), actuators, velocity
  limits. The two trees only repeat body positions, inertias and geoms; tests/test_scenes.cpp
  checks that the compiled arm is identical in every scene, tests/test_kinematics.cpp checks
  it against the DH table.

  Kinematics (lwr_description URDF, shared/notes/reference-facts.md): every joint origin has
  rpy 0 and pos (0,0,z) relative to the previous one:
    a1 0.11 +z | a2 0.2005 -y | a3 0.20 +z | a4 0.20 +y | a5 0.20 +z | a6 0.19 -y | a7 0.078 +z
  Body lwr_base is DH frame 0; site "flange" (body lwr_link7 origin) is the DH flange frame,
  1.1785 m above lwr_base at q = 0.

  Actuation, and how a controller must drive it (src/robot/actuation.hpp does this):
    - <position> lwr_aN: ctrl = commanded joint position q_ref (rad).
    - <velocity> lwr_aN_v: ctrl = commanded joint velocity qd_ref (rad/s), 0 to hold still.
      Together they are a PD law kp (q_ref - q) + kv (qd_ref - qd); the "implicit"
      integrator treats kv implicitly.
    - Gravity and Coriolis compensation is NOT in the actuators: the controller writes
      qfrc_bias of the arm dofs into qfrc_applied before every physics step. Without it
      joint 2 sags by about 0.006 rad at full stretch.
    - Commands come at 50 Hz; call the controller every physics step (0.002 s) in between,
      with q_ref = q_k + qd_k (t - t_k) (first-order hold) and qd_ref = qd_k. Measured on a
      smooth trajectory at up to 0.94 rad/s (tests/test_scenes.cpp): max error 2.4e-3 rad;
      holding q_k instead lags by up to 9.8e-3 rad.
    forcerange = effort limits (176, 176, 100, 100, 100, 38, 38 N m) on each actuator; the
    gravity term in qfrc_applied is not limited by MuJoCo.
  Gains are tuned for timestep 0.002 s: with the armature (reflected rotor inertia)
  sqrt(kp / inertia) * dt stays below 0.3 in every posture; kv gives damping ratios 0.5-1.4.
-->
<mujoco>
  <compiler autolimits="true" angle="radian"/>

  <default>
    <!-- Arm links collide with the world (contype 1 things) but not with each other:
         neighbouring capsules overlap at the joints by design. -->
    <default class="lwr">
      <joint type="hinge" limited="true"/>
      <geom contype="2" conaffinity="1" condim="3" friction="0.8 0.005 0.0001"
            material="lwr_orange" group="0"/>
      <site group="3"/>
      <default class="lwr_grey"><geom material="lwr_grey"/></default>
      <default class="lwr_dark"><geom material="lwr_dark"/></default>

      <!-- Joint axes, limits (deg 170/120 alternating), damping, armature. -->
      <default class="lwr_j1"><joint axis="0 0 1" range="-2.96705972839036 2.96705972839036" damping="2.0" armature="0.5"/></default>
      <default class="lwr_j2"><joint axis="0 -1 0" range="-2.0943951023932 2.0943951023932" damping="2.0" armature="0.5"/></default>
      <default class="lwr_j3"><joint axis="0 0 1" range="-2.96705972839036 2.96705972839036" damping="1.0" armature="0.3"/></default>
      <default class="lwr_j4"><joint axis="0 1 0" range="-2.0943951023932 2.0943951023932" damping="1.0" armature="0.3"/></default>
      <default class="lwr_j5"><joint axis="0 0 1" range="-2.96705972839036 2.96705972839036" damping="0.5" armature="0.1"/></default>
      <default class="lwr_j6"><joint axis="0 -1 0" range="-2.0943951023932 2.0943951023932" damping="0.5" armature="0.1"/></default>
      <default class="lwr_j7"><joint axis="0 0 1" range="-2.96705972839036 2.96705972839036" damping="0.3" armature="0.05"/></default>
    </default>
  </default>

  <asset>
    <material name="lwr_orange" rgba="1.0 0.42 0.05 1" specular="0.4" shininess="0.5"/>
    <material name="lwr_grey" rgba="0.55 0.56 0.58 1" specular="0.5" shininess="0.6"/>
    <material name="lwr_dark" rgba="0.18 0.18 0.2 1" specular="0.3" shininess="0.3"/>
    <material name="tool_black" rgba="0.08 0.08 0.09 1" specular="0.2"/>
    <material name="tool_grey" rgba="0.35 0.36 0.38 1" specular="0.5" shininess="0.6"/>
    <material name="tool_metal" rgba="0.75 0.76 0.78 1" specular="0.9" shininess="0.9"/>
  </asset>

  <actuator>
    <!-- ctrl = joint position (rad); ctrlrange = joint range. -->
    <position name="lwr_a1" joint="lwr_a1" kp="10000" ctrlrange="-2.96705972839036 2.96705972839036" forcerange="-176 176"/>
    <position name="lwr_a2" joint="lwr_a2" kp="10000" ctrlrange="-2.0943951023932 2.0943951023932" forcerange="-176 176"/>
    <position name="lwr_a3" joint="lwr_a3" kp="5000" ctrlrange="-2.96705972839036 2.96705972839036" forcerange="-100 100"/>
    <position name="lwr_a4" joint="lwr_a4" kp="5000" ctrlrange="-2.0943951023932 2.0943951023932" forcerange="-100 100"/>
    <position name="lwr_a5" joint="lwr_a5" kp="2000" ctrlrange="-2.96705972839036 2.96705972839036" forcerange="-100 100"/>
    <position name="lwr_a6" joint="lwr_a6" kp="1000" ctrlrange="-2.0943951023932 2.0943951023932" forcerange="-38 38"/>
    <position name="lwr_a7" joint="lwr_a7" kp="600" ctrlrange="-2.96705972839036 2.96705972839036" forcerange="-38 38"/>
    <!-- ctrl = joint velocity (rad/s); ctrlrange = velocity limit. -->
    <velocity name="lwr_a1_v" joint="lwr_a1" kv="200" ctrlrange="-1.91986217719376 1.91986217719376" forcerange="-176 176"/>
    <velocity name="lwr_a2_v" joint="lwr_a2" kv="280" ctrlrange="-1.91986217719376 1.91986217719376" forcerange="-176 176"/>
    <velocity name="lwr_a3_v" joint="lwr_a3" kv="80" ctrlrange="-2.23402144255274 2.23402144255274" forcerange="-100 100"/>
    <velocity name="lwr_a4_v" joint="lwr_a4" kv="100" ctrlrange="-2.23402144255274 2.23402144255274" forcerange="-100 100"/>
    <velocity name="lwr_a5_v" joint="lwr_a5" kv="28" ctrlrange="-3.56047167406843 3.56047167406843" forcerange="-100 100"/>
    <velocity name="lwr_a6_v" joint="lwr_a6" kv="17" ctrlrange="-3.21140582015481 3.21140582015481" forcerange="-38 38"/>
    <velocity name="lwr_a7_v" joint="lwr_a7" kv="11" ctrlrange="-3.21140582015481 3.21140582015481" forcerange="-38 38"/>
  </actuator>

  <custom>
    <!-- 110 110 128 128 204 184 184 deg/s -->
    <numeric name="lwr_velocity_limit" data="1.91986217719376 1.91986217719376 2.23402144255274 2.23402144255274 3.56047167406843 3.21140582015481 3.21140582015481"/>
  </custom>
</mujoco>
