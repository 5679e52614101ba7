<!-- The lab's pick test (porthos_moves.cpp, ROBOT.md section 8): the table of thesis table 4.2
     (0.75 m deep in x, 2.0 m wide in y, top at 0.38 m, near edge at x = 0.325) and a can the
     Cyton's 0.034 m jaw can hold: radius 0.012 m, height 0.12 m, centre (0.48, -0.20, 0.44).
     The can is a free body of 0.04 kg (a thin-walled aluminium tube with end caps), friction 1.0
     against the claws' rubber 1.2 (MuJoCo takes the larger), torsional friction for a steady
     hold (condim 4, the claws' too), and stiff contacts (solref 4 ms, solimp up to 0.9999) so the
     pads sink 0.1 mm, not 2 mm, into it at the 3 N grip.
     Held by friction alone, MuJoCo's soft friction lets it creep down through the fingers at
     0.15-0.2 mm/s whatever the grip force (3 or 5.5 N); the noslip pass (5 iterations) removes the
     creep: 0 mm over a 5 s hold (tests/unit/test_grip.cpp). It is set only in the pick scenes,
     so the thesis scenes' dynamics and figures stay as measured. -->
<mujoco model="porthos_table_pick">
  <include file="../porthos.xml"/>
  <include file="../world_common.xml"/>
  <option noslip_iterations="5"/>

  <worldbody>
    <body name="table" pos="0.7 0 0.19">
      <geom name="table" type="box" size="0.375 1.0 0.19" material="wood" friction="0.8 0.005 0.0001"/>
    </body>
    <body name="can" pos="0.48 -0.20 0.44">
      <freejoint name="can"/>
      <geom name="can" type="cylinder" size="0.012 0.06" mass="0.04" rgba="0.85 0.1 0.1 1"
            friction="1.0 0.01 0.0001" condim="4" solref="0.004 1" solimp="0.99 0.9999 0.001"/>
    </body>
  </worldbody>

  <keyframe>
    <!-- qpos: base (x y z qw qx qy qz), 4 wheels, 7 arm joints, claw_right, claw_left, can (7). -->
    <key name="home" qpos="0 0 0 1 0 0 0  0 0 0 0  0 0 0 0 0 0 0  0 0  0.48 -0.20 0.44 1 0 0 0"/>
  </keyframe>
</mujoco>
