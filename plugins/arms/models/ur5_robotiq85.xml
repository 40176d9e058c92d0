<!-- UR5 + Robotiq 2F-85 for MuJoCo, built from the same DH table as src/robot_model.cpp
     (Universal Robots' UR5 values: d1 0.089159, a2 -0.425, a3 -0.39225, d4 0.10915, d5 0.09465,
     d6 0.0823; alpha pi/2, 0, 0, pi/2, -pi/2, 0).

     Body k is DH frame k-1 turned by its hinge about local z; its child sits at the joint's fixed
     part Tz(d) Tx(a) Rx(alpha): pos "a 0 d", quat (cos(alpha/2), sin(alpha/2), 0, 0). The root
     turns by pi about z, so the model's frame is ROS base_link, like the DH model's `base`.
     Links are capsules along the DH segments (visual and light collision only: contype 0); the
     fingers collide. Position-controlled joints; the gripper is one position actuator on the
     left finger's closing travel, the right finger follows through an equality.

     Include it inside the scene's base_link body:  <include file=".../ur5_robotiq85.xml"/> needs a
     <mujocoinclude> wrapper, so scenes copy the <body name="ur5_base"> subtree or load this file
     standalone for tests. Width between the pads = 0.085 - 2 * finger_left. TCP site "tcp" is
     0.15 m from the flange (the sink's tcp_offset default). -->
<mujoco model="ur5_robotiq85">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002"/>
  <default>
    <joint damping="5" armature="0.1"/>
    <geom contype="0" conaffinity="0" rgba="0.7 0.7 0.75 1"/>
    <default class="pad">
      <geom contype="1" conaffinity="1" friction="1.5 0.02 0.001" rgba="0.15 0.15 0.15 1"/>
    </default>
  </default>
  <worldbody>
    <body name="ur5_base" quat="0 0 0 1">
      <geom type="cylinder" size="0.075 0.04" pos="0 0 0.04" rgba="0.3 0.3 0.35 1"/>
      <body name="shoulder_link">
        <joint name="shoulder_pan_joint" axis="0 0 1" range="-6.2832 6.2832"/>
        <geom type="capsule" size="0.06" fromto="0 0 0 0 0 0.089159"/>
        <body name="upper_arm_link" pos="0 0 0.089159" quat="0.70710678 0.70710678 0 0">
          <joint name="shoulder_lift_joint" axis="0 0 1" range="-6.2832 6.2832"/>
          <geom type="capsule" size="0.05" fromto="0 0 0 -0.425 0 0"/>
          <body name="forearm_link" pos="-0.425 0 0">
            <joint name="elbow_joint" axis="0 0 1" range="-6.2832 6.2832"/>
            <geom type="capsule" size="0.04" fromto="0 0 0 -0.39225 0 0"/>
            <body name="wrist_1_link" pos="-0.39225 0 0">
              <joint name="wrist_1_joint" axis="0 0 1" range="-6.2832 6.2832"/>
              <geom type="capsule" size="0.04" fromto="0 0 0 0 0 0.10915"/>
              <body name="wrist_2_link" pos="0 0 0.10915" quat="0.70710678 0.70710678 0 0">
                <joint name="wrist_2_joint" axis="0 0 1" range="-6.2832 6.2832"/>
                <geom type="capsule" size="0.04" fromto="0 0 0 0 0 0.09465"/>
                <body name="wrist_3_link" pos="0 0 0.09465" quat="0.70710678 -0.70710678 0 0">
                  <joint name="wrist_3_joint" axis="0 0 1" range="-6.2832 6.2832"/>
                  <geom type="capsule" size="0.035" fromto="0 0 0 0 0 0.0823"/>
                  <!-- DH frame 6 = ROS tool0: z out of the flange -->
                  <body name="flange" pos="0 0 0.0823">
                    <!-- 2F-85 body: coupling and palm, ~0.1 m long -->
                    <geom type="cylinder" size="0.04 0.03" pos="0 0 0.03" rgba="0.2 0.2 0.2 1"/>
                    <geom type="box" size="0.045 0.02 0.02" pos="0 0 0.08" rgba="0.2 0.2 0.2 1"/>
                    <site name="tcp" pos="0 0 0.15" size="0.005"/>
                    <body name="left_finger" pos="0 0.0425 0.13">
                      <joint name="finger_left" type="slide" axis="0 -1 0" range="0 0.0425" damping="2"/>
                      <geom class="pad" type="box" size="0.011 0.004 0.022" pos="0 0.004 0"/>
                    </body>
                    <body name="right_finger" pos="0 -0.0425 0.13">
                      <joint name="finger_right" type="slide" axis="0 1 0" range="0 0.0425" damping="2"/>
                      <geom class="pad" type="box" size="0.011 0.004 0.022" pos="0 -0.004 0"/>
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
  <equality>
    <joint joint1="finger_right" joint2="finger_left" polycoef="0 1 0 0 0"/>
  </equality>
  <actuator>
    <position name="shoulder_pan" joint="shoulder_pan_joint" kp="3000" ctrlrange="-6.2832 6.2832"/>
    <position name="shoulder_lift" joint="shoulder_lift_joint" kp="3000" ctrlrange="-6.2832 6.2832"/>
    <position name="elbow" joint="elbow_joint" kp="3000" ctrlrange="-6.2832 6.2832"/>
    <position name="wrist_1" joint="wrist_1_joint" kp="1000" ctrlrange="-6.2832 6.2832"/>
    <position name="wrist_2" joint="wrist_2_joint" kp="1000" ctrlrange="-6.2832 6.2832"/>
    <position name="wrist_3" joint="wrist_3_joint" kp="1000" ctrlrange="-6.2832 6.2832"/>
    <!-- 2F-85 grip force 20-235 N: the force range caps the squeeze -->
    <position name="gripper" joint="finger_left" kp="2000" ctrlrange="0 0.0425" forcerange="-100 100"/>
  </actuator>
</mujoco>
