<!--
  Spraying scene (paper Sec. V-B, Fig. 5): LWR4+ with a spray nozzle facing a planar
  vertical wall.

  Scaling: real shotcrete nozzles keep 1-2 m from the surface on a boom of several metres.
  Scaled to the LWR's reach (0.79 m shoulder to wrist) the standoff is 0.28 m, about a fifth
  of 1.5 m. The wall stands 1.1 m from the base axis rather than closer because the wrist
  centre sits 0.22 m behind the nozzle tip (flange 0.078 m + nozzle 0.14 m): this way the
  wrist stays 0.6-0.72 m from the shoulder over the whole target area, with the elbow bent
  0.8-1.4 rad, well inside its 2.09 rad limit.

  World frame: floor at z = 0; lwr_base at (0, 0, 0.5), so the shoulder (joint 2) is at
  z = 0.81. Wall face at x = 1.1, normal -x (towards the robot), 1.2 m wide, 1.0 m tall.
  Target area 0.6 m wide x 0.5 m tall centred on (1.1, 0, 0.81): box site "spray_target" on
  the wall surface (hidden, group 3), whose z axis is the wall normal (towards the robot), x
  up, y along the wall, and whose size gives the half extents (0.25 up, 0.3 along, 0.001).
  Site spray_target_vis shades it.

  Geom groups: the wall "wall" is the only geom in group 2, so mj_ray with
  geomgroup = {0, 0, 1, 0, 0, 0} hits nothing else; group 2 is drawn by default
  (mjv_defaultOption shows groups 0-2). Everything else is group 0.
  Keyframe "home": nozzle 0.28 m from the wall centre, pointing at it along the normal.
-->
<mujoco model="spray">
  <include file="lwr4.xml"/>

  <compiler autolimits="true" angle="radian"/>
  <option timestep="0.002" integrator="implicit"/>

  <visual>
    <global offwidth="1920" offheight="1080" azimuth="-130" elevation="-20"/>
    <quality shadowsize="4096"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.4 0.4 0.4" specular="0.1 0.1 0.1"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.75 0.8 0.88" rgb2="0.3 0.35 0.42" width="256" height="256"/>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.42 0.43 0.45" rgb2="0.36 0.37 0.39" width="512" height="512"/>
    <material name="floor" texture="floor" texrepeat="8 8" reflectance="0.05"/>
    <material name="pedestal" rgba="0.28 0.29 0.32 1"/>
    <material name="wall" rgba="0.2 0.38 0.78 1" specular="0.1"/>
    <material name="wall_frame" rgba="0.3 0.3 0.32 1"/>
  </asset>

  <custom>
    <!-- Suggested nozzle-to-surface distance (m), see the scaling note above. -->
    <numeric name="spray_standoff" data="0.28"/>
    <!-- The sprayed surface as a chart for deposition (src/spray/wall.hpp): centre on the face,
         e_u, e_v, wall half sizes, target half sizes. Matches geom "wall" and site spray_target. -->
    <numeric name="wall_plane" data="1.1 0 0.81  0 -1 0  0 0 1  0.6 0.5  0.3 0.25"/>
  </custom>

  <worldbody>
    <light name="sun" pos="-0.5 -0.8 3" dir="0.3 0.25 -1" directional="true" diffuse="0.7 0.7 0.7" castshadow="true"/>
    <light name="fill" pos="-1 1 2.5" dir="0.4 -0.4 -1" directional="true" diffuse="0.25 0.25 0.25" castshadow="false"/>
    <geom name="floor" type="plane" size="3 3 0.05" material="floor"/>

    <camera name="overview" pos="-0.950 -1.750 1.700" xyaxes="0.7593 -0.6508 0 0.2367 0.2762 0.9315"/>

    <geom name="pedestal" type="cylinder" size="0.12 0.245" pos="0 0 0.245" material="pedestal"/>
    <body name="lwr_mount" pos="0 0 0.49">
      <geom name="pedestal_plate" type="box" size="0.13 0.13 0.005" pos="0 0 0.005" material="pedestal"/>
      <body name="lwr_mount_top" pos="0 0 0.01">
        <include file="lwr4_nozzle.xml"/>
      </body>
    </body>

    <!-- The spray surface (group 2) and its stand (group 0). -->
    <geom name="wall" type="box" size="0.01 0.6 0.5" pos="1.11 0 0.81" group="2" material="wall"/>
    <geom name="wall_post_1" type="box" size="0.03 0.03 0.655" pos="1.15 0.63 0.655" material="wall_frame"/>
    <geom name="wall_post_2" type="box" size="0.03 0.03 0.655" pos="1.15 -0.63 0.655" material="wall_frame"/>
    <geom name="wall_foot_1" type="box" size="0.2 0.04 0.015" pos="1.15 0.63 0.015" material="wall_frame"/>
    <geom name="wall_foot_2" type="box" size="0.2 0.04 0.015" pos="1.15 -0.63 0.015" material="wall_frame"/>
    <site name="spray_target" type="box" size="0.25 0.3 0.001" pos="1.1 0 0.81" quat="0.707107 0 -0.707107 0" group="3"/>
    <!-- The same rectangle, drawn 2 mm in front of the wall so it does not z-fight. -->
    <site name="spray_target_vis" type="box" size="0.25 0.3 0.001" pos="1.098 0 0.81" quat="0.707107 0 -0.707107 0"
          rgba="0.55 0.85 1 0.45"/>
  </worldbody>

  <!-- qpos: lwr_a1..a7 (found by Gauss-Newton on the nozzle pose). ctrl: 7 positions, 7 velocities. -->
  <keyframe>
    <key name="home" qpos="0 -0.8780 0 1.4089 0 0.7160 0" ctrl="0 -0.8780 0 1.4089 0 0.7160 0  0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
