<!--
  Porthos mobile manipulator: Pioneer P3-AT base, aluminium support tower, Kinect v1 and a
  Cyton I 7-DOF arm with a 2-finger gripper. Built from primitives with the numbers of
  ../shared/porthos/ROBOT.md (variant A: upstream p2os base frames + 2016 mounts).

  This file is the single source of truth for the robot's geometry and dynamics: the planning
  library builds its kinematic and collision model from the compiled model, and the URDF export is
  generated from it. Scenes include it (mjcf/scenes/*.xml); it is not a complete world by itself.

  Conventions
  - base_link sits on the ground between the axles, x forward, z up (its free joint is "base").
  - Joint origins are the URDF's (xyz + rpy, rpy = fixed-axis X, Y, Z = MJCF eulerseq "XYZ").
  - Geom groups: 0 world, 1 robot collision/visual, 2 robot visual-only decoration.
  - Wheel radius 0.111 m everywhere (geometry, axle height and drive kinematics), see README.
-->
<mujoco model="porthos">
  <compiler angle="radian" eulerseq="XYZ" autolimits="true" inertiafromgeom="auto"/>
  <option timestep="0.002" integrator="Euler" cone="elliptic" impratio="10"/>

  <visual>
    <global offwidth="1280" offheight="960" fovy="45"/>
    <quality shadowsize="0" offsamples="0"/>
    <map znear="0.01" zfar="50"/>
  </visual>

  <default>
    <default class="porthos">
      <geom group="1" contype="1" conaffinity="1" condim="3" friction="0.8 0.005 0.0001"
            rgba="0.55 0.55 0.58 1"/>
      <default class="chassis">
        <geom rgba="0.75 0.12 0.10 1"/>
      </default>
      <default class="wheel">
        <!-- Rubber tyres on a smooth lab floor (mu 0.5, as the floor): a higher friction makes the
             skid-steer base hop while it turns in place. -->
        <geom type="cylinder" size="0.111 0.048" euler="1.5707963 0 0" friction="0.5 0.005 0.0001"
              rgba="0.12 0.12 0.12 1"/>
        <!-- Gearbox viscous friction and reflected rotor inertia. -->
        <joint type="hinge" axis="0 1 0" damping="0.05" armature="0.02"/>
      </default>
      <default class="tower">
        <geom type="box" rgba="0.78 0.80 0.82 1"/>
      </default>
      <default class="cyton">
        <geom type="box" rgba="0.15 0.15 0.17 1"/>
        <!-- Servo gear trains: reflected rotor inertia (armature) and viscous friction. -->
        <joint type="hinge" armature="0.004" damping="0.05"/>
        <default class="cyton_bracket">
          <geom rgba="0.82 0.82 0.85 1"/>
        </default>
        <default class="cyton_wrist">
          <joint armature="0.0015" damping="0.02"/>
        </default>
        <default class="claw">
          <geom rgba="0.25 0.25 0.28 1" friction="1.2 0.02 0.0001" condim="4"/>
          <joint type="slide" armature="0.01" damping="0.5"/>
        </default>
      </default>
      <default class="decor">
        <geom group="2" contype="0" conaffinity="0" mass="0"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base_link" childclass="porthos">
      <freejoint name="base"/>
      <!-- P3-AT body with batteries low in the chassis: 12 kg, centre of mass 0.13 m up. -->
      <inertial pos="0 0 0.13" mass="12.0" diaginertia="0.1155 0.2835 0.3260"/>
      <geom name="chassis" class="chassis" type="box" pos="0 0 0.177" size="0.2486 0.1404 0.0956"/>
      <geom name="top_plate" type="box" pos="0.003 0 0.274" size="0.2541 0.1915 0.0033"
            rgba="0.15 0.15 0.15 1"/>
      <geom name="front_sonar" class="chassis" type="box" pos="0.191 0 0.249" size="0.062 0.140 0.0185"
            rgba="0.85 0.75 0.2 1"/>
      <geom name="back_sonar" class="chassis" type="box" pos="-0.185 0 0.248" size="0.062 0.140 0.0185"
            rgba="0.85 0.75 0.2 1"/>
      <site name="base_imu" pos="0 0 0.177"/>

      <body name="front_left_wheel_link" pos="0.135 0.197 0.111">
        <joint name="front_left_wheel" class="wheel"/>
        <inertial pos="0 0 0" mass="0.5" diaginertia="0.00192 0.00308 0.00192"/>
        <geom name="front_left_wheel" class="wheel"/>
      </body>
      <body name="front_right_wheel_link" pos="0.135 -0.197 0.111">
        <joint name="front_right_wheel" class="wheel"/>
        <inertial pos="0 0 0" mass="0.5" diaginertia="0.00192 0.00308 0.00192"/>
        <geom name="front_right_wheel" class="wheel"/>
      </body>
      <body name="rear_left_wheel_link" pos="-0.134 0.197 0.111">
        <joint name="rear_left_wheel" class="wheel"/>
        <inertial pos="0 0 0" mass="0.5" diaginertia="0.00192 0.00308 0.00192"/>
        <geom name="rear_left_wheel" class="wheel"/>
      </body>
      <body name="rear_right_wheel_link" pos="-0.134 -0.197 0.111">
        <joint name="rear_right_wheel" class="wheel"/>
        <inertial pos="0 0 0" mass="0.5" diaginertia="0.00192 0.00308 0.00192"/>
        <geom name="rear_right_wheel" class="wheel"/>
      </body>

      <!-- Support tower ("suporte"), boxes of ROBOT.md 4.4; frame 1.474 kg, control box 0.45 kg. -->
      <body name="suporte">
        <inertial pos="-0.012 0 0.57" mass="1.924" diaginertia="0.060 0.040 0.030"/>
        <geom name="suporte_left_post" class="tower" pos="0.003 0.145 0.578" size="0.03 0.015 0.30"/>
        <geom name="suporte_right_post" class="tower" pos="0.003 -0.145 0.578" size="0.03 0.015 0.30"/>
        <geom name="suporte_left_foot" class="tower" pos="0.003 0.145 0.2995" size="0.073 0.015 0.0215"/>
        <geom name="suporte_right_foot" class="tower" pos="0.003 -0.145 0.2995" size="0.073 0.015 0.0215"/>
        <geom name="suporte_kinect_bar" class="tower" pos="0.003 0 0.893" size="0.03 0.16 0.015"/>
        <geom name="suporte_arm_bar" class="tower" pos="0.003 0 0.438" size="0.03 0.13 0.015"/>
        <geom name="suporte_monitor_bar" class="tower" pos="-0.0395 0 0.6255" size="0.0125 0.16 0.0125"/>
        <geom name="arm_control_box" class="tower" pos="-0.036 0 0.4755" size="0.069 0.13 0.0525"
              rgba="0.2 0.2 0.22 1"/>
      </body>

      <!-- Kinect v1, pitched 45.1 degrees down; frame x is the viewing axis (ROBOT.md 5.1). -->
      <body name="kinect_link" pos="0.0681 -0.0100 0.9450" quat="0.9234 0.0002 0.3838 0.0005">
        <inertial pos="-0.02 0 0" mass="0.44" diaginertia="0.0028 0.0002 0.0028"/>
        <geom name="kinect_body" type="box" pos="-0.02 0 0" size="0.0365 0.138 0.019"
              rgba="0.08 0.08 0.08 1"/>
        <geom name="kinect_lens" class="decor" type="cylinder" pos="0.0165 0.012 0" size="0.008 0.001"
              euler="0 1.5707963 0" rgba="0.1 0.1 0.4 1"/>
        <!-- MuJoCo cameras look along their -z with +y up: image right = -y, up = +z here. -->
        <camera name="kinect" pos="0 0 0" xyaxes="0 -1 0 0 0 1" fovy="44"/>
      </body>

      <!-- Cyton I arm, mounted on the top plate (ROBOT.md 6). Inertials from the URDF, products of
           inertia sign-corrected; collision boxes cover each link's mesh (ROBOT.md 2.4). -->
      <body name="link0" childclass="cyton" pos="0.083 0.071 0.278">
        <inertial pos="0.093366 -0.065977 0.038030" mass="0.40583"
                  fullinertia="8.2976e-4 8.6815e-4 1.0372e-3 -1.1485e-5 -8.1234e-5 2.8245e-6"/>
        <geom name="link0" pos="0.0850 -0.0710 0.04225" size="0.0850 0.0710 0.04225"/>

        <body name="link1" pos="0.099 -0.071 0.0845" euler="1.5708 -3.382e-20 -3.141">
          <joint name="shoulder_base" axis="0 -1 0" range="-1.5708 1.5708"/>
          <inertial pos="-0.0045279 0.015309 0.0058769" mass="0.17897"
                    fullinertia="4.0944e-4 4.9769e-4 1.7854e-4 1.2113e-5 6.3351e-6 -1.5436e-5"/>
          <!-- Turntable U-bracket: plate plus two cheeks. -->
          <geom name="link1_plate" class="cyton_bracket" pos="0 0.00275 0" size="0.0676 0.00275 0.0798"/>
          <geom name="link1_cheek_a" class="cyton_bracket" pos="0 0.02525 0.0535" size="0.0676 0.02525 0.0265"/>
          <geom name="link1_cheek_b" class="cyton_bracket" pos="0 0.02525 -0.0535" size="0.0676 0.02525 0.0265"/>

          <body name="link2" pos="0 0.0355 0" euler="3.1416 -1.568 3.1416">
            <joint name="shoulder_pitch" axis="1 0 0" range="-1.4835 1.4835" armature="0.008" damping="0.08"/>
            <inertial pos="-0.0065594 0.081209 -2.1283e-10" mass="0.17025"
                      fullinertia="1.6239e-4 1.2941e-4 2.4238e-4 -2.4141e-5 -1.9315e-12 3.7242e-13"/>
            <!-- Servo body above the pitch axis, and the bracket around the axis as a cylinder
                 along it (a box there would sweep into link0 as the shoulder pitches). -->
            <geom name="link2" pos="-0.0090 0.0660 0" size="0.0480 0.0605 0.0310"/>
            <geom name="link2_hub" type="cylinder" pos="-0.0090 0.0060 0" size="0.0250 0.0480"
                  euler="0 1.5707963 0"/>

            <body name="link3" pos="0.008 0.1065 0" euler="0 4.1059e-05 0">
              <joint name="shoulder_yaw" axis="0 -1 0" range="-1.5708 1.5708"/>
              <inertial pos="-0.0037056 0.037257 4.318e-06" mass="0.074076"
                        fullinertia="4.9764e-05 1.9187e-05 5.8759e-05 4.2562e-06 -1.1853e-09 5.6798e-09"/>
              <geom name="link3" class="cyton_bracket" pos="-0.00625 0.0430 0" size="0.03675 0.0430 0.0200"/>

              <body name="link4" pos="0 0.06745 0" euler="0 -4.996e-14 0">
                <joint name="elbow_pitch" axis="1 0 0" range="-1.4835 1.4835"/>
                <inertial pos="-0.00453034 0.0720346 -1.35437e-09" mass="0.0672669"
                          fullinertia="4.6716e-05 3.1398e-05 6.4805e-05 -4.3520e-06 -2.6302e-12 6.8658e-13"/>
                <geom name="link4" pos="-0.0060 0.0455 0" size="0.0365 0.0580 0.0250"/>

                <body name="link5" pos="0.0015 0.0875 0" euler="3.1416 0.0004604 3.1416">
                  <joint name="wrist_roll" class="cyton_wrist" axis="0 -1 0" range="-1.5708 1.5708"/>
                  <inertial pos="0.0045683 0.0474225 -3.47376e-06" mass="0.0513764"
                            fullinertia="3.2738e-05 9.9250e-06 3.7851e-05 -3.3171e-06 1.9063e-09 2.2561e-09"/>
                  <geom name="link5" class="cyton_bracket" pos="0.00775 0.04425 0" size="0.0265 0.04425 0.0160"/>

                  <body name="link6" pos="0 0.06995 0" euler="0 1.5708 0">
                    <joint name="wrist_yaw" class="cyton_wrist" axis="0 0 -1" range="-1.1345 1.1345"/>
                    <inertial pos="-0.0052229 0.050156 0.0077539" mass="0.045233"
                              fullinertia="2.1686e-05 1.2099e-05 2.3580e-05 1.8794e-06 1.7894e-09 -1.1437e-09"/>
                    <geom name="link6" pos="-0.0090 0.03625 0.00775" size="0.02525 0.04875 0.0285"/>

                    <body name="link7" pos="0 0.06645 0.00775" euler="0 -3.4333e-11 0">
                      <joint name="wrist_pitch" class="cyton_wrist" axis="-1 0 0" range="-1.1781 1.1781"/>
                      <inertial pos="-0.016212 0.037635 0.009234" mass="0.04349"
                                fullinertia="1.1991e-05 1.7894e-05 1.6777e-05 9.3011e-07 1.5295e-06 -1.1506e-06"/>
                      <geom name="link7" class="cyton_bracket" pos="-0.0103 0.0200 0.0094" size="0.0355 0.0325 0.0239"/>
                      <!-- Tool centre point: between the finger pads. -->
                      <site name="gripper_tcp" pos="-0.0091826 0.0665 0" size="0.004" rgba="1 0.5 0 1"
                            group="2"/>

                      <body name="claw1" pos="-0.0091826 0.0555 0" euler="0 0.0026969 0">
                        <joint name="claw_right" class="claw" axis="1 0 0.0026969" range="0 0.017"/>
                        <inertial pos="0.0052069 0.010995 1.4043e-05" mass="0.0052092"
                                  fullinertia="5.9848e-07 2.5868e-07 4.7294e-07 4.9952e-08 3.3858e-10 1.3472e-10"/>
                        <geom name="claw1" class="claw" pos="0.0075 0.0110 0" size="0.0075 0.0160 0.0100"/>
                      </body>
                      <body name="claw2" pos="-0.0091826 0.0555 0" euler="3.1416 4.6484e-13 3.1416">
                        <joint name="claw_left" class="claw" axis="-1 0 0" range="-0.017 0"/>
                        <inertial pos="0.0053418 0.010995 -8.0075e-14" mass="0.0052092"
                                  fullinertia="5.9848e-07 2.5868e-07 4.7294e-07 4.9952e-08 -5.8306e-20 -2.3368e-20"/>
                        <geom name="claw2" class="claw" pos="0.0076 0.0110 0" size="0.0075 0.0160 0.0100"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <!-- The fingers meet when closed (q = 0): in contact by design. -->
    <exclude body1="claw1" body2="claw2"/>
  </contact>

  <actuator>
    <!-- Torque actuators limited to the servo torques (thesis table 3.1). -->
    <motor name="shoulder_base" joint="shoulder_base" ctrlrange="-2.42 2.42"/>
    <motor name="shoulder_pitch" joint="shoulder_pitch" ctrlrange="-5.88 5.88"/>
    <motor name="shoulder_yaw" joint="shoulder_yaw" ctrlrange="-2.42 2.42"/>
    <motor name="elbow_pitch" joint="elbow_pitch" ctrlrange="-2.94 2.94"/>
    <motor name="wrist_roll" joint="wrist_roll" ctrlrange="-0.54 0.54"/>
    <motor name="wrist_yaw" joint="wrist_yaw" ctrlrange="-0.54 0.54"/>
    <motor name="wrist_pitch" joint="wrist_pitch" ctrlrange="-0.54 0.54"/>
    <motor name="claw_right" joint="claw_right" ctrlrange="-5.5 5.5"/>
    <motor name="claw_left" joint="claw_left" ctrlrange="-5.5 5.5"/>
    <!-- P3-AT gear motors, one per wheel; each side gets one command (skid steer). -->
    <motor name="front_left_wheel" joint="front_left_wheel" ctrlrange="-12 12"/>
    <motor name="front_right_wheel" joint="front_right_wheel" ctrlrange="-12 12"/>
    <motor name="rear_left_wheel" joint="rear_left_wheel" ctrlrange="-12 12"/>
    <motor name="rear_right_wheel" joint="rear_right_wheel" ctrlrange="-12 12"/>
  </actuator>

  <sensor>
    <!-- Yaw-rate gyro (the P3-AT's optional gyro): slip compensation and odometry heading. -->
    <gyro name="base_gyro" site="base_imu"/>
  </sensor>

  <!-- Per-joint velocity limits (rad/s, m/s) from the data sheet; MuJoCo has no such attribute, so
       the controllers and the planners read them from here. shoulder_yaw uses the URDF's 3.74. -->
  <custom>
    <!-- Planning groups and the end effector (MoveIt's group "arm", end-effector link link7). -->
    <text name="group/arm"
          data="shoulder_base shoulder_pitch shoulder_yaw elbow_pitch wrist_roll wrist_yaw wrist_pitch"/>
    <text name="group/gripper" data="claw_right claw_left"/>
    <text name="group/wheels" data="front_left_wheel front_right_wheel rear_left_wheel rear_right_wheel"/>
    <text name="end_effector" data="link7"/>
    <numeric name="velocity_limit/shoulder_base" data="7.48"/>
    <numeric name="velocity_limit/shoulder_pitch" data="6.16"/>
    <numeric name="velocity_limit/shoulder_yaw" data="3.74"/>
    <numeric name="velocity_limit/elbow_pitch" data="6.16"/>
    <numeric name="velocity_limit/wrist_roll" data="5.8177"/>
    <numeric name="velocity_limit/wrist_yaw" data="5.8177"/>
    <numeric name="velocity_limit/wrist_pitch" data="5.8177"/>
    <numeric name="velocity_limit/claw_right" data="0.017"/>
    <numeric name="velocity_limit/claw_left" data="0.017"/>
    <!-- Drive: wheel radius (m), wheel separation of the unicycle model (m), speed limits. -->
    <numeric name="drive/wheel_radius" data="0.111"/>
    <numeric name="drive/wheel_separation" data="0.40"/>
    <numeric name="drive/max_linear_velocity" data="1.0"/>
    <numeric name="drive/max_angular_velocity" data="2.0"/>
    <numeric name="drive/max_linear_acceleration" data="1.0"/>
    <numeric name="drive/max_angular_acceleration" data="3.0"/>
    <!-- Skid steering turns the base about 1.9x slower than the unicycle model says on this floor
         (measured in this model); the slip compensation starts from it and keeps adapting. -->
    <numeric name="drive/turn_slip_factor" data="1.9"/>
  </custom>
</mujoco>
