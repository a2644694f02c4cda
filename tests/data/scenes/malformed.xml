<!-- Not well-formed XML: the body element is never closed. -->
<mujoco model="malformed">
  <worldbody>
    <body name="b">
      <geom type="sphere" size="0.1"/>
  </worldbody>
</mujoco>
