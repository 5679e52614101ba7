<!-- Thesis table 4.1: a 20 x 20 m area (x, y in [0, 20]) closed by walls and split by a 0.3 m thick
     wall along x = 10 with one 1.0 m wide gap centred at y = 10. The robot starts at (1, 1, 0);
     the goal (17, 17, -pi) is in the other half. -->
<mujoco model="porthos_narrow_passage">
  <include file="../porthos.xml"/>
  <include file="../world_common.xml"/>

  <worldbody>
    <geom name="wall_south" type="box" pos="10 -0.1 0.25" size="10.2 0.1 0.25" material="wall"/>
    <geom name="wall_north" type="box" pos="10 20.1 0.25" size="10.2 0.1 0.25" material="wall"/>
    <geom name="wall_west" type="box" pos="-0.1 10 0.25" size="0.1 10.2 0.25" material="wall"/>
    <geom name="wall_east" type="box" pos="20.1 10 0.25" size="0.1 10.2 0.25" material="wall"/>
    <geom name="divider_south" type="box" pos="10 4.75 0.25" size="0.15 4.75 0.25" material="wall"/>
    <geom name="divider_north" type="box" pos="10 15.25 0.25" size="0.15 4.75 0.25" material="wall"/>
    <site name="goal" type="cylinder" size="0.15 0.001" pos="17 17 0.001" rgba="0.1 0.7 0.2 0.6"/>
  </worldbody>

  <keyframe>
    <!-- qpos: base (x y z qw qx qy qz), 4 wheels, 7 arm joints, claw_right, claw_left. -->
    <key name="home" qpos="1 1 0 1 0 0 0  0 0 0 0  0 0 0 0 0 0 0  0 0"/>
  </keyframe>
</mujoco>
