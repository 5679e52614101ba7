<!-- Mobile pick and place: the can of table_pick (radius 0.012 m, height 0.12 m, 0.04 kg) on a
     table 1.3 m ahead of the robot, out of the arm's reach from the start pose, and a second
     table 2.1 m to the robot's left to carry it to. Both tables are 0.38 m high and 0.75 m deep,
     like thesis table 4.2's; the can stands 0.155 m from table_a's near edge, as in table_pick. -->
<mujoco model="porthos_two_tables">
  <include file="../porthos.xml"/>
  <include file="../world_common.xml"/>
  <!-- Holding by friction: see table_pick.xml. -->
  <option noslip_iterations="5"/>

  <worldbody>
    <body name="table_a" pos="2.0 0 0.19">
      <geom name="table_a" type="box" size="0.375 0.6 0.19" material="wood" friction="0.8 0.005 0.0001"/>
    </body>
    <body name="table_b" pos="0 2.5 0.19">
      <geom name="table_b" type="box" size="0.6 0.375 0.19" material="wood" friction="0.8 0.005 0.0001"/>
    </body>
    <body name="can" pos="1.78 -0.20 0.44">
      <freejoint name="can"/>
      <geom name="can" type="cylinder" size="0.012 0.06" mass="0.04" rgba="0.85 0.1 0.1 1"
            friction="1.0 0.01 0.0001" condim="4" solref="0.004 1" solimp="0.99 0.9999 0.001"/>
    </body>
  </worldbody>

  <keyframe>
    <!-- qpos: base (x y z qw qx qy qz), 4 wheels, 7 arm joints, claw_right, claw_left, can (7). -->
    <key name="home" qpos="0 0 0 1 0 0 0  0 0 0 0  0 0 0 0 0 0 0  0 0  1.78 -0.20 0.44 1 0 0 0"/>
  </keyframe>
</mujoco>
