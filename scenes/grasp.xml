<!--
  Grasping scene (paper Sec. V-A, Fig. 2): LWR4+ with the 3-finger gripper on a pedestal, a
  table with graspable objects in three colours between fixed obstacles, and a bin beside the
  table. Clear the table into the bin.

  World frame: floor at z = 0; the arm base (lwr_base) at (0, 0, 0.7), x pointing over the
  table. Table top at z = 0.7, x 0.25..0.85, y -0.45..0.45. Bin on a stand at (0.05, -0.55).
  Objects: free bodies obj_<colour>_<n>, 4-7 cm, 0.05-0.3 kg. Obstacles: obstacle_<n> (static).
  Keyframe "home": gripper 0.3 m above the table centre, pointing down, fingers open.
-->
<mujoco model="grasp">
  <include file="lwr4.xml"/>
  <include file="gripper_defs.xml"/>

  <compiler autolimits="true" angle="radian"/>
  <!-- Elliptic friction cones with impratio 10: a held object slips 0.1-0.6 mm in 2 s,
       against 1-3.5 mm with the default pyramidal cones (tests/test_scenes.cpp, GraspPick). -->
  <!-- Euler, not implicit: the implicit integrator of MuJoCo 2.2.2 differentiates the RNE over all 52
       dofs (the objects' free joints) at every step, a quarter of a trial; the velocity servo is
       stable explicitly (h kv / (I + armature) <= 1.1 < 2 on every joint). -->
  <!-- Sparse Jacobians: "auto" takes dense below 60 dofs (here 52), but the objects' free joints
       make the constraint Jacobian mostly zeros; sparse makes a trial 1.6x faster (17x against 11x
       real time, CPU), same physics up to round-off. -->
  <option timestep="0.002" integrator="Euler" cone="elliptic" impratio="10" jacobian="sparse"/>
  <!-- njmax 500, nconmax 100: a trial uses at most 145 constraint rows and 34 contacts (measured:
       d->maxuse_efc, maxuse_con over direct, noisy and 6-object trials on both grasp scenes); at
       2000 / 400 every mj_makeData zeroed about 0.6 s of arrays that grow with njmax squared (4 a
       trial: the env, the task's kinematics, the problem, the probe), as long as the trial's own
       physics. Trajectories are identical (cycles digests); a full buffer is a MuJoCo warning,
       which ends the run as unstable, so a shortage cannot go unnoticed. -->
  <size njmax="500" nconmax="100"/>

  <visual>
    <global offwidth="1920" offheight="1080" azimuth="150" elevation="-25"/>
    <quality shadowsize="4096"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.4 0.4 0.4" specular="0.1 0.1 0.1"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.75 0.8 0.88" rgb2="0.3 0.35 0.42" width="256" height="256"/>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.42 0.43 0.45" rgb2="0.36 0.37 0.39" width="512" height="512"/>
    <material name="floor" texture="floor" texrepeat="8 8" reflectance="0.05"/>
    <material name="table" rgba="0.72 0.6 0.45 1" specular="0.2"/>
    <material name="table_leg" rgba="0.3 0.3 0.32 1"/>
    <material name="pedestal" rgba="0.28 0.29 0.32 1"/>
    <material name="obstacle" rgba="0.85 0.85 0.82 1" specular="0.3"/>
    <material name="bin" rgba="0.2 0.22 0.25 1"/>
    <material name="red" rgba="0.85 0.12 0.1 1" specular="0.3"/>
    <material name="green" rgba="0.15 0.7 0.2 1" specular="0.3"/>
    <material name="blue" rgba="0.12 0.3 0.85 1" specular="0.3"/>
  </asset>

  <default>
    <!-- Static world geoms and objects: contype 1 touches everything, including the arm. -->
    <default class="obj">
      <geom condim="4" friction="0.9 0.01 0.0001" solref="0.004 1" group="0"/>
      <joint type="free" damping="0.0005"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0.8 -0.6 3" dir="-0.25 0.2 -1" directional="true" diffuse="0.7 0.7 0.7" castshadow="true"/>
    <light name="fill" pos="-1 1 2.5" dir="0.4 -0.4 -1" directional="true" diffuse="0.25 0.25 0.25" castshadow="false"/>
    <geom name="floor" type="plane" size="3 3 0.05" material="floor"/>

    <camera name="overview" pos="1.950 -1.450 1.850" xyaxes="0.6345 0.7729 0 -0.3246 0.2665 0.9075"/>

    <geom name="pedestal" type="cylinder" size="0.12 0.345" pos="0 0 0.345" material="pedestal"/>
    <body name="lwr_mount" pos="0 0 0.69">
      <geom name="pedestal_plate" type="box" size="0.13 0.13 0.005" pos="0 0 0.005" material="pedestal"/>
      <body name="lwr_mount_top" pos="0 0 0.01">
        <include file="lwr4_gripper.xml"/>
      </body>
    </body>

    <!-- Table: top surface at z = 0.7. -->
    <geom name="table_top" type="box" size="0.3 0.45 0.02" pos="0.55 0 0.68" material="table"/>
    <geom name="table_leg_1" type="box" size="0.025 0.025 0.33" pos="0.3 0.42 0.33" material="table_leg"/>
    <geom name="table_leg_2" type="box" size="0.025 0.025 0.33" pos="0.8 0.42 0.33" material="table_leg"/>
    <geom name="table_leg_3" type="box" size="0.025 0.025 0.33" pos="0.3 -0.42 0.33" material="table_leg"/>
    <geom name="table_leg_4" type="box" size="0.025 0.025 0.33" pos="0.8 -0.42 0.33" material="table_leg"/>

    <!-- Fixed obstacles between the objects. -->
    <geom name="obstacle_1" type="box" size="0.02 0.02 0.09" pos="0.52 -0.07 0.79" material="obstacle"/>
    <geom name="obstacle_2" type="cylinder" size="0.025 0.07" pos="0.64 0.2 0.77" material="obstacle"/>
    <geom name="obstacle_3" type="box" size="0.11 0.012 0.045" pos="0.5 0.3 0.745" euler="0 0 0.25" material="obstacle"/>
    <geom name="obstacle_4" type="box" size="0.012 0.09 0.06" pos="0.76 -0.22 0.76" material="obstacle"/>

    <!-- Bin: open box of five geoms on a stand, inside 0.26 x 0.26 x 0.12, floor at z = 0.6. -->
    <geom name="bin_stand" type="box" size="0.1 0.1 0.29" pos="0.05 -0.55 0.29" material="table_leg"/>
    <body name="bin" pos="0.05 -0.55 0.58">
      <geom name="bin_floor" type="box" size="0.14 0.14 0.01" pos="0 0 0.01" material="bin"/>
      <geom name="bin_wall_xp" type="box" size="0.01 0.14 0.06" pos="0.13 0 0.08" material="bin"/>
      <geom name="bin_wall_xn" type="box" size="0.01 0.14 0.06" pos="-0.13 0 0.08" material="bin"/>
      <geom name="bin_wall_yp" type="box" size="0.12 0.01 0.06" pos="0 0.13 0.08" material="bin"/>
      <geom name="bin_wall_yn" type="box" size="0.12 0.01 0.06" pos="0 -0.13 0.08" material="bin"/>
    </body>

    <!-- Graspable objects, resting on the table top (z = 0.7 + half height). MuJoCo 2.2.2
         finds a single contact between a cylinder and a box, so a standing cylinder rocks;
         each cylinder therefore stands on a thin inscribed box foot 0.5 mm proud of its base
         (box-box contacts are multi-point). -->
    <body name="obj_red_1" pos="0.42 0.13 0.725" euler="0 0 0.3" childclass="obj">
      <freejoint name="obj_red_1"/>
      <geom name="obj_red_1" type="box" size="0.025 0.025 0.025" mass="0.12" material="red"/>
    </body>
    <body name="obj_red_2" pos="0.63 -0.1 0.7355" childclass="obj">
      <freejoint name="obj_red_2"/>
      <geom name="obj_red_2" type="cylinder" size="0.025 0.035" mass="0.15" material="red"/>
      <geom name="obj_red_2_foot" type="box" size="0.0175 0.0175 0.002" pos="0 0 -0.0335" mass="0.001" material="red"/>
    </body>
    <body name="obj_green_1" pos="0.55 0.07 0.725" euler="0 0 -0.5" childclass="obj">
      <freejoint name="obj_green_1"/>
      <geom name="obj_green_1" type="box" size="0.03 0.02 0.025" mass="0.1" material="green"/>
    </body>
    <body name="obj_green_2" pos="0.4 -0.17 0.7305" childclass="obj">
      <freejoint name="obj_green_2"/>
      <geom name="obj_green_2" type="cylinder" size="0.03 0.03" mass="0.2" material="green"/>
      <geom name="obj_green_2_foot" type="box" size="0.0210 0.0210 0.002" pos="0 0 -0.0285" mass="0.001" material="green"/>
    </body>
    <body name="obj_blue_1" pos="0.7 0.08 0.73" euler="0 0 0.9" childclass="obj">
      <freejoint name="obj_blue_1"/>
      <geom name="obj_blue_1" type="box" size="0.035 0.025 0.03" mass="0.25" material="blue"/>
    </body>
    <body name="obj_blue_2" pos="0.55 -0.3 0.7305" childclass="obj">
      <freejoint name="obj_blue_2"/>
      <geom name="obj_blue_2" type="cylinder" size="0.02 0.03" mass="0.08" material="blue"/>
      <geom name="obj_blue_2_foot" type="box" size="0.0140 0.0140 0.002" pos="0 0 -0.0285" mass="0.001" material="blue"/>
    </body>
  </worldbody>
  <!-- qpos order: lwr_a1..a7, gripper a_1 a_2 a_3 b_1.. c_3, then each object's free joint
       (x y z qw qx qy qz) in body order. Object poses must equal the bodies' pos/euler above
       (tests/test_scenes.cpp checks). ctrl: 7 joint positions, 7 joint velocities, gripper. -->
  <keyframe>
    <key name="home"
         qpos="0 -0.4430 0 1.3709 0 -1.3277 0
               -0.3 0.15 0.15 -0.3 0.15 0.15 -0.3 0.15 0.15
               0.42 0.13 0.725 0.988771 0 0 0.149438
               0.63 -0.1 0.7355 1 0 0 0
               0.55 0.07 0.725 0.968912 0 0 -0.247404
               0.4 -0.17 0.7305 1 0 0 0
               0.7 0.08 0.73 0.900447 0 0 0.434966
               0.55 -0.3 0.7305 1 0 0 0"
         ctrl="0 -0.4430 0 1.3709 0 -1.3277 0  0 0 0 0 0 0 0  -0.3"/>
  </keyframe>
</mujoco>
