<!-- Thesis table 4.2: a table 0.75 m deep (x) by 2.0 m wide (y), top at 0.38 m, near edge at
     x = 0.325, and a can (radius 0.03 m, height 0.12 m) standing on it at (0.48, 0, 0.38).
     The can is a free body. Note the Cyton's jaw opens 0.034 m at most, less than this can's
     0.06 m diameter: it can be pushed, or grasped once scaled down (see docs). -->
<mujoco model="porthos_table_can">
  <include file="../porthos.xml"/>
  <include file="../world_common.xml"/>

  <worldbody>
    <body name="table" pos="0.7 0 0.19">
      <geom name="table" type="box" size="0.375 1.0 0.19" material="wood" friction="0.8 0.005 0.0001"/>
    </body>
    <body name="can" pos="0.48 0 0.44">
      <freejoint name="can"/>
      <geom name="can" type="cylinder" size="0.03 0.06" mass="0.10" rgba="0.85 0.1 0.1 1"
            friction="1.0 0.01 0.0001" condim="4"/>
    </body>
  </worldbody>

  <keyframe>
    <!-- qpos: base (x y z qw qx qy qz), 4 wheels, 7 arm joints, claw_right, claw_left, can (7). -->
    <key name="home" qpos="0 0 0 1 0 0 0  0 0 0 0  0 0 0 0 0 0 0  0 0  0.48 0 0.44 1 0 0 0"/>
  </keyframe>
</mujoco>
