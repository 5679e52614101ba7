<!-- Test scene for numerical blow-up: a free box whose home keyframe flings it at 1e11 m/s, so
     the very first step diverges (MuJoCo's bad-velocity check). The server must survive it. -->
<mujoco model="unstable">
  <include file="../../mjcf/porthos.xml"/>
  <include file="../../mjcf/world_common.xml"/>
  <worldbody>
    <body name="rocket" pos="2 0 0.2">
      <freejoint name="rocket"/>
      <geom name="rocket" type="box" size="0.1 0.1 0.1" mass="1"/>
    </body>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0 0 0 1 0 0 0  0 0 0 0  0 0 0 0 0 0 0  0 0  2 0 0.2 1 0 0 0"
         qvel="0 0 0 0 0 0  0 0 0 0  0 0 0 0 0 0 0  0 0  0 0 1e11 0 0 0"/>
  </keyframe>
</mujoco>
