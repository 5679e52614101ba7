<!-- Default world: the robot at the origin facing +x on a flat floor. -->
<mujoco model="porthos_empty">
  <include file="../porthos.xml"/>
  <include file="../world_common.xml"/>

  <keyframe>
    <!-- qpos: base (x y z qw qx qy qz), 4 wheels, 7 arm joints, claw_right, claw_left. -->
    <key name="home" qpos="0 0 0 1 0 0 0  0 0 0 0  0 0 0 0 0 0 0  0 0"/>
  </keyframe>
</mujoco>
