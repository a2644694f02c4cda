<!-- Well-formed XML but not MJCF: a geom attribute MuJoCo does not know. -->
<mujoco model="bad_attribute">
  <worldbody>
    <geom type="sphere" size="0.1" colour="red"/>
  </worldbody>
</mujoco>
