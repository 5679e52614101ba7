<!-- Thesis experiment 2 (fig. 4.9-4.10): a fixed cylinder, 0.40 m across and 0.5 m tall, at (1, 0).
     The base plans from (0, 0, 0) to (1.8, 0.55, pi/2) around it. -->
<mujoco model="porthos_cylinder">
  <include file="../porthos.xml"/>
  <include file="../world_common.xml"/>

  <worldbody>
    <geom name="cylinder_obstacle" type="cylinder" size="0.20 0.25" pos="1 0 0.25" material="wall"/>
    <site name="goal" type="cylinder" size="0.05 0.001" pos="1.8 0.55 0.001" rgba="0.1 0.7 0.2 0.6"/>
  </worldbody>

  <keyframe>
    <!-- qpos: base (x y z qw qx qy qz), 4 wheels, 7 arm joints, claw_right, claw_left. -->
    <key name="home" qpos="0 0 0 1 0 0 0  0 0 0 0  0 0 0 0 0 0 0  0 0"/>
  </keyframe>
</mujoco>
