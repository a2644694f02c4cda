<!-- An arm with eight joints lwr_a1..lwr_a8: sabench must refuse it rather than ignore lwr_a8. -->
<mujoco model="arm8">
  <worldbody>
    <body name="lwr_base">
      <geom type="cylinder" size="0.05 0.05" mass="1"/>
      <body pos="0 0 0.1">
        <joint name="lwr_a1" type="hinge" axis="0 0 1" limited="true" range="-2 2"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.1" size="0.03" mass="1"/>
        <body pos="0 0 0.1">
          <joint name="lwr_a2" type="hinge" axis="0 0 1" limited="true" range="-2 2"/>
          <geom type="capsule" fromto="0 0 0 0 0 0.1" size="0.03" mass="1"/>
          <body pos="0 0 0.1">
            <joint name="lwr_a3" type="hinge" axis="0 0 1" limited="true" range="-2 2"/>
            <geom type="capsule" fromto="0 0 0 0 0 0.1" size="0.03" mass="1"/>
            <body pos="0 0 0.1">
              <joint name="lwr_a4" type="hinge" axis="0 0 1" limited="true" range="-2 2"/>
              <geom type="capsule" fromto="0 0 0 0 0 0.1" size="0.03" mass="1"/>
              <body pos="0 0 0.1">
                <joint name="lwr_a5" type="hinge" axis="0 0 1" limited="true" range="-2 2"/>
                <geom type="capsule" fromto="0 0 0 0 0 0.1" size="0.03" mass="1"/>
                <body pos="0 0 0.1">
                  <joint name="lwr_a6" type="hinge" axis="0 0 1" limited="true" range="-2 2"/>
                  <geom type="capsule" fromto="0 0 0 0 0 0.1" size="0.03" mass="1"/>
                  <body pos="0 0 0.1">
                    <joint name="lwr_a7" type="hinge" axis="0 0 1" limited="true" range="-2 2"/>
                    <geom type="capsule" fromto="0 0 0 0 0 0.1" size="0.03" mass="1"/>
                    <body pos="0 0 0.1">
                      <joint name="lwr_a8" type="hinge" axis="0 0 1" limited="true" range="-2 2"/>
                      <geom type="capsule" fromto="0 0 0 0 0 0.1" size="0.03" mass="1"/>
                      <site name="flange" pos="0 0 0.1"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <custom>
    <numeric name="lwr_velocity_limit" data="1.9 1.9 2.2 2.2 3.5 3.2 3.2"/>
  </custom>
</mujoco>
