<!--
  Spray nozzle tool: a body tree to include inside the flange body (lwr_link7). Adapter,
  barrel and a tapered tip along the flange z axis. Site "nozzle" at the tip; its z axis is
  the spray axis (same direction as the flange z), 0.14 m out from the flange.
-->
<mujoco>
  <body name="nozzle_tool">
    <inertial pos="0 0 0.05" mass="0.4" diaginertia="0.0006 0.0006 0.0002"/>
    <geom name="nozzle_adapter" material="tool_metal" type="cylinder" size="0.038 0.008" pos="0 0 0.008"/>
    <geom name="nozzle_barrel" material="tool_grey" type="cylinder" size="0.022 0.04" pos="0 0 0.056"/>
    <geom name="nozzle_hose" material="tool_black" type="capsule" size="0.009" fromto="0.022 0 0.03 0.06 0 -0.02"/>
    <geom name="nozzle_taper" material="tool_metal" type="cylinder" size="0.015 0.0125" pos="0 0 0.1085"/>
    <geom name="nozzle_tip" material="tool_black" type="cylinder" size="0.008 0.008" pos="0 0 0.132"/>
    <site name="nozzle" pos="0 0 0.14" size="0.006"/>
  </body>
</mujoco>
