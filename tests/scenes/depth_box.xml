<!-- Test scene for depth correctness: a wide box on a slide joint along x (its front face is at
     x = the joint's position) and a level camera looking along +x at x = 0.3, z = 1.2. -->
<mujoco model="depth_box">
  <include file="../../mjcf/porthos.xml"/>
  <include file="../../mjcf/world_common.xml"/>
  <worldbody>
    <camera name="level_cam" pos="0.3 0 1.2" xyaxes="0 -1 0 0 0 1" fovy="45"/>
    <body name="target" pos="0 0 1.0">
      <joint name="target_x" type="slide" axis="1 0 0" range="0 10"/>
      <geom name="target" type="box" pos="0.05 0 0" size="0.05 3 3" rgba="0.3 0.6 0.9 1"/>
    </body>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0 0 0 1 0 0 0  0 0 0 0  0 0 0 0 0 0 0  0 0  2"/>
  </keyframe>
</mujoco>
