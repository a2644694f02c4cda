<!--
  KUKA LWR4+ body tree with the spray nozzle (nozzle.xml) on the flange. Include inside the
  scene body the arm stands on; also include lwr4.xml at the top level. Why there are two
  tree files: see lwr4.xml. Keep this tree identical to the one in lwr4_gripper.xml apart
  from the tool include (tests/test_scenes.cpp compares them).
-->
<mujoco>
  <body name="lwr_base" childclass="lwr">
    <inertial pos="0 0 0.05" mass="2.0" diaginertia="0.008 0.008 0.008"/>
    <geom name="lwr_base_foot" class="lwr_dark" type="cylinder" size="0.095 0.01" pos="0 0 0.01"/>
    <geom name="lwr_base_body" class="lwr_dark" type="cylinder" size="0.07 0.045" pos="0 0 0.065"/>
    <body name="lwr_link1" pos="0 0 0.11">
      <joint name="lwr_a1" class="lwr_j1"/>
      <inertial pos="0 0 0.12" mass="2.7" diaginertia="0.0114 0.0114 0.0049"/>
      <geom name="lwr_link1_ring" class="lwr_grey" type="cylinder" size="0.066 0.008" pos="0 0 0.008"/>
      <geom name="lwr_link1" type="capsule" size="0.063" fromto="0 0 0.03 0 0 0.2005"/>
      <body name="lwr_link2" pos="0 0 0.2005">
        <joint name="lwr_a2" class="lwr_j2"/>
        <inertial pos="0 0 0.09" mass="2.7" diaginertia="0.0114 0.0114 0.0049"/>
        <geom name="lwr_link2_hub" type="cylinder" size="0.063 0.062" quat="0.707107 0.707107 0 0"/>
        <geom name="lwr_link2_cap" class="lwr_grey" type="cylinder" size="0.045 0.066" quat="0.707107 0.707107 0 0"/>
        <geom name="lwr_link2" type="capsule" size="0.06" fromto="0 0 0 0 0 0.17"/>
        <body name="lwr_link3" pos="0 0 0.2">
          <joint name="lwr_a3" class="lwr_j3"/>
          <inertial pos="0 0 0.11" mass="2.5" diaginertia="0.0106 0.0106 0.0045"/>
          <geom name="lwr_link3_ring" class="lwr_grey" type="cylinder" size="0.062 0.008" pos="0 0 0.008"/>
          <geom name="lwr_link3" type="capsule" size="0.06" fromto="0 0 0.03 0 0 0.2"/>
          <body name="lwr_link4" pos="0 0 0.2">
            <joint name="lwr_a4" class="lwr_j4"/>
            <inertial pos="0 0 0.09" mass="2.5" diaginertia="0.0106 0.0106 0.0045"/>
            <geom name="lwr_link4_hub" type="cylinder" size="0.06 0.06" quat="0.707107 0.707107 0 0"/>
            <geom name="lwr_link4_cap" class="lwr_grey" type="cylinder" size="0.043 0.064" quat="0.707107 0.707107 0 0"/>
            <geom name="lwr_link4" type="capsule" size="0.057" fromto="0 0 0 0 0 0.17"/>
            <body name="lwr_link5" pos="0 0 0.2">
              <joint name="lwr_a5" class="lwr_j5"/>
              <inertial pos="0 0 0.1" mass="1.7" diaginertia="0.0064 0.0064 0.0026"/>
              <geom name="lwr_link5_ring" class="lwr_grey" type="cylinder" size="0.058 0.008" pos="0 0 0.008"/>
              <geom name="lwr_link5" type="capsule" size="0.055" fromto="0 0 0.03 0 0 0.19"/>
              <body name="lwr_link6" pos="0 0 0.19">
                <joint name="lwr_a6" class="lwr_j6"/>
                <inertial pos="0 0 0.01" mass="1.6" diaginertia="0.003 0.003 0.0025"/>
                <geom name="lwr_link6_hub" type="cylinder" size="0.055 0.055" quat="0.707107 0.707107 0 0"/>
                <geom name="lwr_link6_cap" class="lwr_grey" type="cylinder" size="0.04 0.058" quat="0.707107 0.707107 0 0"/>
                <geom name="lwr_link6" class="lwr_grey" type="cylinder" size="0.042 0.025" pos="0 0 0.04"/>
                <body name="lwr_link7" pos="0 0 0.078">
                  <joint name="lwr_a7" class="lwr_j7"/>
                  <inertial pos="0 0 -0.006" mass="0.3" diaginertia="0.00015 0.00015 0.00024"/>
                  <geom name="lwr_link7" class="lwr_dark" type="cylinder" size="0.038 0.006" pos="0 0 -0.006"/>
                  <site name="flange" pos="0 0 0" size="0.01"/>
                  <include file="nozzle.xml"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </body>
</mujoco>
