<!--
  Spraying on a curved surface (the paper's future work): a section of a tunnel lining, a
  concave cylinder with a horizontal axis along y (the tunnel's axis), seen from inside.
  Same arm, nozzle, base and scaling as spray.xml.

  Scaling: a lining of 4-6 m radius scaled like the standoff (about 1:4) gives R = 1.2 m.
  Cylinder axis: the line x = -0.1, z = 0.81 (shoulder height), so the surface passes through
  (1.1, 0, 0.81) like the planar wall, with its normal there along -x. The section spans
  elevation angles -0.6..0.6 rad (z 0.12..1.50) and y -0.6..0.6, built from 24 flat boxes
  wall_0..wall_23 of 0.05 rad each, overlapping by 4 % so rays find no gaps; facet error
  against the true cylinder is under 0.4 mm.

  Target area: y -0.3..0.3, elevation -0.2..0.2 rad (0.48 m of arc), centred on
  (1.1, 0, 0.81). Box site "spray_target" (hidden, group 3) sits at its centre on the surface:
  z = surface normal towards the robot, x up along the arc, y along the axis; its size gives
  the half extents (0.24 m of arc, 0.3 m along y). Sites spray_target_vis_0..7 shade the area.

  Geom groups: only the wall_N geoms are in group 2 (mj_ray geomgroup = {0, 0, 1, 0, 0, 0});
  group 2 is drawn by default. Everything else is group 0.
  Keyframe "home": nozzle 0.28 m from the surface centre along the normal (same as spray.xml).
-->
<mujoco model="spray_curved">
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

  <default>
    <default class="wall"><geom type="box" group="2" material="wall"/></default>
    <default class="target"><site type="box" rgba="0.55 0.85 1 0.45"/></default>
  </default>

  <custom>
    <!-- Suggested nozzle-to-surface distance (m), as in spray.xml. -->
    <numeric name="spray_standoff" data="0.28"/>
    <!-- The sprayed surface as a chart (src/spray/wall.hpp): centre, e_u, e_v, radius, arc = 1
         (v runs along the circumference), wall half sizes (0.72 = 0.6 rad x 1.2 m), target. -->
    <numeric name="wall_cylinder" data="1.1 0 0.81  0 -1 0  0 0 1  1.2 1  0.6 0.72  0.3 0.24"/>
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

    <!-- The lining (group 2) and its stand (group 0). -->
    <geom name="wall_0" class="wall" pos="0.9154 0 0.1520" euler="0 0.5750 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_1" class="wall" pos="0.9470 0 0.2035" euler="0 0.5250 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_2" class="wall" pos="0.9760 0 0.2566" euler="0 0.4750 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_3" class="wall" pos="1.0024 0 0.3111" euler="0 0.4250 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_4" class="wall" pos="1.0259 0 0.3668" euler="0 0.3750 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_5" class="wall" pos="1.0467 0 0.4236" euler="0 0.3250 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_6" class="wall" pos="1.0645 0 0.4814" euler="0 0.2750 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_7" class="wall" pos="1.0795 0 0.5400" euler="0 0.2250 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_8" class="wall" pos="1.0915 0 0.5993" euler="0 0.1750 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_9" class="wall" pos="1.1006 0 0.6591" euler="0 0.1250 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_10" class="wall" pos="1.1066 0 0.7193" euler="0 0.0750 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_11" class="wall" pos="1.1096 0 0.7798" euler="0 0.0250 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_12" class="wall" pos="1.1096 0 0.8402" euler="0 -0.0250 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_13" class="wall" pos="1.1066 0 0.9007" euler="0 -0.0750 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_14" class="wall" pos="1.1006 0 0.9609" euler="0 -0.1250 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_15" class="wall" pos="1.0915 0 1.0207" euler="0 -0.1750 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_16" class="wall" pos="1.0795 0 1.0800" euler="0 -0.2250 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_17" class="wall" pos="1.0645 0 1.1386" euler="0 -0.2750 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_18" class="wall" pos="1.0467 0 1.1964" euler="0 -0.3250 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_19" class="wall" pos="1.0259 0 1.2532" euler="0 -0.3750 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_20" class="wall" pos="1.0024 0 1.3089" euler="0 -0.4250 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_21" class="wall" pos="0.9760 0 1.3634" euler="0 -0.4750 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_22" class="wall" pos="0.9470 0 1.4165" euler="0 -0.5250 0" size="0.01 0.6 0.0312"/>
    <geom name="wall_23" class="wall" pos="0.9154 0 1.4680" euler="0 -0.5750 0" size="0.01 0.6 0.0312"/>
    <site name="spray_target_vis_0" class="target" pos="1.0797 0 0.6014" euler="0 0.1750 0" size="0.001 0.3 0.0300"/>
    <site name="spray_target_vis_1" class="target" pos="1.0887 0 0.6606" euler="0 0.1250 0" size="0.001 0.3 0.0300"/>
    <site name="spray_target_vis_2" class="target" pos="1.0946 0 0.7202" euler="0 0.0750 0" size="0.001 0.3 0.0300"/>
    <site name="spray_target_vis_3" class="target" pos="1.0976 0 0.7801" euler="0 0.0250 0" size="0.001 0.3 0.0300"/>
    <site name="spray_target_vis_4" class="target" pos="1.0976 0 0.8399" euler="0 -0.0250 0" size="0.001 0.3 0.0300"/>
    <site name="spray_target_vis_5" class="target" pos="1.0946 0 0.8998" euler="0 -0.0750 0" size="0.001 0.3 0.0300"/>
    <site name="spray_target_vis_6" class="target" pos="1.0887 0 0.9594" euler="0 -0.1250 0" size="0.001 0.3 0.0300"/>
    <site name="spray_target_vis_7" class="target" pos="1.0797 0 1.0186" euler="0 -0.1750 0" size="0.001 0.3 0.0300"/>

    <geom name="wall_post_1" type="box" size="0.03 0.03 0.75" pos="1.16 0.63 0.75" material="wall_frame"/>
    <geom name="wall_post_2" type="box" size="0.03 0.03 0.75" pos="1.16 -0.63 0.75" material="wall_frame"/>
    <geom name="wall_foot_1" type="box" size="0.2 0.04 0.015" pos="1.12 0.63 0.015" material="wall_frame"/>
    <geom name="wall_foot_2" type="box" size="0.2 0.04 0.015" pos="1.12 -0.63 0.015" material="wall_frame"/>
    <site name="spray_target" type="box" size="0.24 0.3 0.001" pos="1.1 0 0.81" quat="0.707107 0 -0.707107 0" group="3"/>
  </worldbody>

  <!-- qpos: lwr_a1..a7 (found by Gauss-Newton on the nozzle pose). ctrl: 7 positions, 7 velocities. -->
  <keyframe>
    <key name="home" qpos="0 -0.8780 0 1.4089 0 0.7160 0" ctrl="0 -0.8780 0 1.4089 0 0.7160 0  0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
