<!-- binpick_ur10e cell ([UR10e-binpick]): UR10e + OnRobot RG6 over a bin of screws, a lighter and a
     marker pen lying at random; an intermediate station (a clean dark plate, where a picked part is
     re-detected) and a placing pattern (a block with a 3 x 4 grid of holes: screws go in upright).

     Camera: IDS UI-5480CP (2560x1920, 2.2 um pixels) with a 12 mm lens, so
     fovy = 2 atan(1920 * 2.2 um / 2 / 12 mm) = 19.96 deg; the scene renders it at 640x480
     (same field of view). It is eye-in-hand: mounted on the UR10e's flange tool0 (in the arm
     model), which starts at the "shot" pose 0.85 m above the bin floor (the whole bin in view):
     the joint values below are the UR closed-form IK of flange (0.6, -0.25, 0.86) in the arm's
     base frame, z down (elbow up). Object poses here are one fixed random draw; the nodes'
     pose_jitter / yaw_jitter / seed parameters randomise them further. -->
<mujoco model="binpick_ur10e">
  <compiler angle="degree" texturedir="textures"/>
  <!-- Elliptic friction cones with impratio 10 (MuJoCo's advice for grasping): with the default
       pyramidal cone a screw held in the RG6's jaws crept 8 mm out of them and turned 12 deg while it
       was carried to the pattern (plugins/sim/tests/sim_binpick_test.cpp). -->
  <option timestep="0.002" cone="elliptic" impratio="10"/>
  <statistic extent="1" center="0.5 0 0.8"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality offsamples="0"/>
    <map znear="0.05" zfar="10"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.2 0.2 0.2" specular="0 0 0"/>
  </visual>
  <asset>
    <material name="steel" rgba="0.62 0.64 0.66 1" specular="0.6" shininess="0.6"/>
    <material name="thread" rgba="0.38 0.39 0.41 1" specular="0.6" shininess="0.6"/>
    <material name="lighter" rgba="0.85 0.1 0.1 1" specular="0.3"/>
    <material name="pen_body" rgba="0.95 0.95 0.92 1" specular="0.2"/>
    <material name="pen_cap" rgba="0.05 0.1 0.6 1" specular="0.2"/>
    <material name="bin" rgba="0.2 0.35 0.55 1"/>
    <!-- The intermediate station's plate has the bin's colour: the detector, trained on the bin,
         took the lighter on a black plate for the pen or a screw in most frames. -->
    <material name="station" rgba="0.2 0.35 0.55 1"/>
    <material name="pattern" rgba="0.9 0.9 0.88 1"/>
    <material name="hole" rgba="0.02 0.02 0.02 1"/>
    <texture name="table" type="2d" builtin="flat" rgb1="0.6 0.6 0.58" mark="random" random="0.04" markrgb="0.45 0.45 0.43"
             width="256" height="256"/>
    <material name="table" texture="table" texrepeat="4 4"/>
    <material name="floor" rgba="0.35 0.35 0.37 1"/>
    <material name="dark" rgba="0.15 0.15 0.17 1"/>
    <!-- [UR10e-binpick] §3.2's calibration board: 8x5 inner corners, 10 mm squares, white margin -->
    <texture name="calibration_board" type="2d" file="calibration_board.png"/>
    <material name="calibration_board" texture="calibration_board" specular="0" shininess="0"/>
  </asset>
  <!-- The parts weigh 15-25 g. MuJoCo scales contact stiffness with the bodies' mass, so with the
       default soft contact (solref 0.02) a gripper's squeeze sinks millimetres into such a light
       part and the jaws chatter on it; the stiff contact of the finger pads keeps a grasp still.
       The screws' thread: ridges on the tail half of the shank (drawn only, no contact), as the
       paper's screws have it ([UR10e-binpick] §3.7 tells the tail by its lines).
       Rolling and torsional friction (condim 6): with sliding friction alone a released screw rolls
       on for a station's width, which no steel screw on a plate does.
       The screws have hexagon heads, modelled as a box across the flats (13 mm, 6 mm high): standing
       head down, a box face on the socket's floor gets several contact points, as a flat head has; a
       cylinder's face gets one (MuJoCo's general convex collision), and about half the screws released upright
       fell over against the socket's wall (41 deg). -->
  <default>
    <default class="part">
      <geom solref="0.004 1" solimp="0.95 0.99 0.001" condim="6" friction="1 0.02 0.002"/>
    </default>
  </default>
  <!-- the UR10e + OnRobot RG6 + wrist camera (plugins/arms/models, generated from the DH table) -->
  <include file="../../arms/models/ur10e_rg6_defs.xml"/>
  <custom>
    <numeric name="qpos:ur10e_shoulder_pan_joint" data="-0.666027767"/>
    <numeric name="qpos:ur10e_shoulder_lift_joint" data="-1.627446422"/>
    <numeric name="qpos:ur10e_elbow_joint" data="1.299431852"/>
    <numeric name="qpos:ur10e_wrist_1_joint" data="-1.242781757"/>
    <numeric name="qpos:ur10e_wrist_2_joint" data="-1.570796327"/>
    <numeric name="qpos:ur10e_wrist_3_joint" data="-2.236824094"/>
  </custom>
  <worldbody>
    <!-- a view of the whole cell for pictures (docs/images); no graph uses it -->
    <camera name="overview" pos="1.7 -1.4 1.8" xyaxes="0.74594 0.66602 -0.00000 -0.27477 0.30774 0.91093" fovy="50"/>
    <light name="ceiling" pos="0.5 -0.1 2.5" dir="0 0 -1" diffuse="0.55 0.55 0.55" specular="0.2 0.2 0.2" castshadow="false"/>
    <geom name="floor" type="plane" size="4 4 0.1" material="floor"/>
    <body name="work_table" pos="0.4 0 0">
      <geom name="table_top" type="box" pos="0 0 0.78" size="0.6 0.7 0.02" material="table"/>
      <geom type="box" pos="0 0 0.38" size="0.05 0.05 0.38" material="dark"/>
    </body>

    <!-- ARM ATTACH POINT: the UR10e base on the table, with the arm model included. -->
    <body name="ur10e_base" pos="0 0 0.8">
      <include file="../../arms/models/ur10e_rg6_body.xml"/>
    </body>

    <!-- the bin: inner 0.36 x 0.26 m, 8 cm walls, floor top at z = 0.81 -->
    <body name="bin" pos="0.6 -0.25 0.8">
      <geom name="bin_floor" type="box" pos="0 0 0.005" size="0.19 0.14 0.005" material="bin"/>
      <geom type="box" pos="0.185 0 0.045" size="0.005 0.14 0.035" material="bin"/>
      <geom type="box" pos="-0.185 0 0.045" size="0.005 0.14 0.035" material="bin"/>
      <geom type="box" pos="0 0.135 0.045" size="0.19 0.005 0.035" material="bin"/>
      <geom type="box" pos="0 -0.135 0.045" size="0.19 0.005 0.035" material="bin"/>
    </body>
    <!-- the calibration board, flat on the table beside the bin, for `graspflow calibrate` (docs/calibration.md):
         11 x 8 squares of 10 mm with the margin; a plane geom, so only rendered, never touched -->
    <geom name="calibration_board" type="plane" pos="0.35 -0.55 0.8005" size="0.055 0.04 0.001" material="calibration_board"
          contype="0" conaffinity="0"/>
    <!-- intermediate station: a dark plate where a part is released and detected again -->
    <geom name="station" type="box" pos="0.6 0.12 0.805" size="0.08 0.08 0.005" material="station"/>
    <!-- tray for the parts no socket takes (the lighter, the pen): three lanes 5 cm apart along y, each
         part laid down along x with its head towards +x (station_pick's flat_labels); the lane marks
         are drawn only -->
    <geom name="tray" type="box" pos="0.55 0.40 0.805" size="0.08 0.085 0.005" material="pattern"/>
    <geom name="lane_0" type="box" pos="0.55 0.35 0.8101" size="0.07 0.0015 0.0001" material="hole" contype="0" conaffinity="0"/>
    <geom name="lane_1" type="box" pos="0.55 0.40 0.8101" size="0.07 0.0015 0.0001" material="hole" contype="0" conaffinity="0"/>
    <geom name="lane_2" type="box" pos="0.55 0.45 0.8101" size="0.07 0.0015 0.0001" material="hole" contype="0" conaffinity="0"/>
    <!-- placing pattern: 3 x 4 slots, 30 mm pitch: each a socket 19 mm square and 14 mm deep (four
         2 mm walls) that a screw's 13 mm head stands in, head down ([UR10e-binpick] §6) -->
    <body name="pattern" pos="0.35 0.4 0.8">
      <geom name="pattern_block" type="box" pos="0 0 0.01" size="0.07 0.055 0.01" material="pattern"/>
      <geom name="hole_00" type="cylinder" pos="-0.045 -0.030 0.0201" size="0.0055 0.0001" material="hole" contype="0" conaffinity="0"/>
      <geom name="hole_01" type="cylinder" pos="-0.015 -0.030 0.0201" size="0.0055 0.0001" material="hole" contype="0" conaffinity="0"/>
      <geom name="hole_02" type="cylinder" pos="0.015 -0.030 0.0201" size="0.0055 0.0001" material="hole" contype="0" conaffinity="0"/>
      <geom name="hole_03" type="cylinder" pos="0.045 -0.030 0.0201" size="0.0055 0.0001" material="hole" contype="0" conaffinity="0"/>
      <geom name="hole_10" type="cylinder" pos="-0.045 0.000 0.0201" size="0.0055 0.0001" material="hole" contype="0" conaffinity="0"/>
      <geom name="hole_11" type="cylinder" pos="-0.015 0.000 0.0201" size="0.0055 0.0001" material="hole" contype="0" conaffinity="0"/>
      <geom name="hole_12" type="cylinder" pos="0.015 0.000 0.0201" size="0.0055 0.0001" material="hole" contype="0" conaffinity="0"/>
      <geom name="hole_13" type="cylinder" pos="0.045 0.000 0.0201" size="0.0055 0.0001" material="hole" contype="0" conaffinity="0"/>
      <geom name="hole_20" type="cylinder" pos="-0.045 0.030 0.0201" size="0.0055 0.0001" material="hole" contype="0" conaffinity="0"/>
      <geom name="hole_21" type="cylinder" pos="-0.015 0.030 0.0201" size="0.0055 0.0001" material="hole" contype="0" conaffinity="0"/>
      <geom name="hole_22" type="cylinder" pos="0.015 0.030 0.0201" size="0.0055 0.0001" material="hole" contype="0" conaffinity="0"/>
      <geom name="hole_23" type="cylinder" pos="0.045 0.030 0.0201" size="0.0055 0.0001" material="hole" contype="0" conaffinity="0"/>
      <geom name="socket_00_xm" type="box" pos="-0.0555 -0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_00_xp" type="box" pos="-0.0345 -0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_00_ym" type="box" pos="-0.0450 -0.0405 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_00_yp" type="box" pos="-0.0450 -0.0195 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_01_xm" type="box" pos="-0.0255 -0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_01_xp" type="box" pos="-0.0045 -0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_01_ym" type="box" pos="-0.0150 -0.0405 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_01_yp" type="box" pos="-0.0150 -0.0195 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_02_xm" type="box" pos="0.0045 -0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_02_xp" type="box" pos="0.0255 -0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_02_ym" type="box" pos="0.0150 -0.0405 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_02_yp" type="box" pos="0.0150 -0.0195 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_03_xm" type="box" pos="0.0345 -0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_03_xp" type="box" pos="0.0555 -0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_03_ym" type="box" pos="0.0450 -0.0405 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_03_yp" type="box" pos="0.0450 -0.0195 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_10_xm" type="box" pos="-0.0555 0.0000 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_10_xp" type="box" pos="-0.0345 0.0000 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_10_ym" type="box" pos="-0.0450 -0.0105 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_10_yp" type="box" pos="-0.0450 0.0105 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_11_xm" type="box" pos="-0.0255 0.0000 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_11_xp" type="box" pos="-0.0045 0.0000 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_11_ym" type="box" pos="-0.0150 -0.0105 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_11_yp" type="box" pos="-0.0150 0.0105 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_12_xm" type="box" pos="0.0045 0.0000 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_12_xp" type="box" pos="0.0255 0.0000 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_12_ym" type="box" pos="0.0150 -0.0105 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_12_yp" type="box" pos="0.0150 0.0105 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_13_xm" type="box" pos="0.0345 0.0000 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_13_xp" type="box" pos="0.0555 0.0000 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_13_ym" type="box" pos="0.0450 -0.0105 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_13_yp" type="box" pos="0.0450 0.0105 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_20_xm" type="box" pos="-0.0555 0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_20_xp" type="box" pos="-0.0345 0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_20_ym" type="box" pos="-0.0450 0.0195 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_20_yp" type="box" pos="-0.0450 0.0405 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_21_xm" type="box" pos="-0.0255 0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_21_xp" type="box" pos="-0.0045 0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_21_ym" type="box" pos="-0.0150 0.0195 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_21_yp" type="box" pos="-0.0150 0.0405 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_22_xm" type="box" pos="0.0045 0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_22_xp" type="box" pos="0.0255 0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_22_ym" type="box" pos="0.0150 0.0195 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_22_yp" type="box" pos="0.0150 0.0405 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_23_xm" type="box" pos="0.0345 0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_23_xp" type="box" pos="0.0555 0.0300 0.027" size="0.001 0.0115 0.007" material="pattern"/>
      <geom name="socket_23_ym" type="box" pos="0.0450 0.0195 0.027" size="0.0095 0.001 0.007" material="pattern"/>
      <geom name="socket_23_yp" type="box" pos="0.0450 0.0405 0.027" size="0.0095 0.001 0.007" material="pattern"/>
    </body>


    <body name="obj_screw_0" childclass="part" pos="0.539 -0.248 0.8175" euler="0 0 -47">
      <freejoint/>
      <geom type="capsule" fromto="-0.03 0 0 0.028 0 0" size="0.004" material="steel" mass="0.015"/>
      <geom type="cylinder" fromto="-0.0279 0 0 -0.0271 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0254 0 0 -0.0246 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0229 0 0 -0.0221 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0204 0 0 -0.0196 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0179 0 0 -0.0171 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0154 0 0 -0.0146 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0129 0 0 -0.0121 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0104 0 0 -0.0096 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0079 0 0 -0.0071 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0054 0 0 -0.0046 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0029 0 0 -0.0021 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="box" pos="0.031 0 0" size="0.003 0.0065 0.0065" material="steel" mass="0.005"/>
    </body>
    <body name="obj_screw_1" childclass="part" pos="0.622 -0.226 0.8175" euler="0 0 -156">
      <freejoint/>
      <geom type="capsule" fromto="-0.03 0 0 0.028 0 0" size="0.004" material="steel" mass="0.015"/>
      <geom type="cylinder" fromto="-0.0279 0 0 -0.0271 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0254 0 0 -0.0246 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0229 0 0 -0.0221 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0204 0 0 -0.0196 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0179 0 0 -0.0171 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0154 0 0 -0.0146 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0129 0 0 -0.0121 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0104 0 0 -0.0096 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0079 0 0 -0.0071 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0054 0 0 -0.0046 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0029 0 0 -0.0021 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="box" pos="0.031 0 0" size="0.003 0.0065 0.0065" material="steel" mass="0.005"/>
    </body>
    <body name="obj_screw_2" childclass="part" pos="0.496 -0.300 0.8175" euler="0 0 -87">
      <freejoint/>
      <geom type="capsule" fromto="-0.03 0 0 0.028 0 0" size="0.004" material="steel" mass="0.015"/>
      <geom type="cylinder" fromto="-0.0279 0 0 -0.0271 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0254 0 0 -0.0246 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0229 0 0 -0.0221 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0204 0 0 -0.0196 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0179 0 0 -0.0171 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0154 0 0 -0.0146 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0129 0 0 -0.0121 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0104 0 0 -0.0096 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0079 0 0 -0.0071 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0054 0 0 -0.0046 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0029 0 0 -0.0021 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="box" pos="0.031 0 0" size="0.003 0.0065 0.0065" material="steel" mass="0.005"/>
    </body>
    <body name="obj_screw_3" childclass="part" pos="0.530 -0.162 0.8175" euler="0 0 -11">
      <freejoint/>
      <geom type="capsule" fromto="-0.03 0 0 0.028 0 0" size="0.004" material="steel" mass="0.015"/>
      <geom type="cylinder" fromto="-0.0279 0 0 -0.0271 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0254 0 0 -0.0246 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0229 0 0 -0.0221 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0204 0 0 -0.0196 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0179 0 0 -0.0171 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0154 0 0 -0.0146 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0129 0 0 -0.0121 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0104 0 0 -0.0096 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0079 0 0 -0.0071 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0054 0 0 -0.0046 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0029 0 0 -0.0021 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="box" pos="0.031 0 0" size="0.003 0.0065 0.0065" material="steel" mass="0.005"/>
    </body>
    <body name="obj_screw_4" childclass="part" pos="0.703 -0.247 0.8175" euler="0 0 50">
      <freejoint/>
      <geom type="capsule" fromto="-0.03 0 0 0.028 0 0" size="0.004" material="steel" mass="0.015"/>
      <geom type="cylinder" fromto="-0.0279 0 0 -0.0271 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0254 0 0 -0.0246 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0229 0 0 -0.0221 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0204 0 0 -0.0196 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0179 0 0 -0.0171 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0154 0 0 -0.0146 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0129 0 0 -0.0121 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0104 0 0 -0.0096 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0079 0 0 -0.0071 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0054 0 0 -0.0046 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0029 0 0 -0.0021 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="box" pos="0.031 0 0" size="0.003 0.0065 0.0065" material="steel" mass="0.005"/>
    </body>
    <body name="obj_screw_5" childclass="part" pos="0.506 -0.238 0.8175" euler="0 0 132">
      <freejoint/>
      <geom type="capsule" fromto="-0.03 0 0 0.028 0 0" size="0.004" material="steel" mass="0.015"/>
      <geom type="cylinder" fromto="-0.0279 0 0 -0.0271 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0254 0 0 -0.0246 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0229 0 0 -0.0221 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0204 0 0 -0.0196 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0179 0 0 -0.0171 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0154 0 0 -0.0146 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0129 0 0 -0.0121 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0104 0 0 -0.0096 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0079 0 0 -0.0071 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0054 0 0 -0.0046 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="cylinder" fromto="-0.0029 0 0 -0.0021 0 0" size="0.00405" material="thread" mass="0" contype="0" conaffinity="0"/>
      <geom type="box" pos="0.031 0 0" size="0.003 0.0065 0.0065" material="steel" mass="0.005"/>
    </body>
    <body name="obj_lighter" childclass="part" pos="0.545 -0.194 0.8170" euler="0 0 8">
      <freejoint/>
      <geom type="box" size="0.04 0.0125 0.0065" material="lighter" mass="0.02"/>
      <geom type="box" pos="0.043 0 0" size="0.004 0.011 0.006" material="steel" mass="0.003"/>
    </body>
    <body name="obj_marker" childclass="part" pos="0.659 -0.301 0.8200" euler="0 0 87">
      <freejoint/>
      <geom type="cylinder" fromto="-0.06 0 0 0.045 0 0" size="0.009" material="pen_body" mass="0.012"/>
      <geom type="cylinder" fromto="0.045 0 0 0.07 0 0" size="0.0095" material="pen_cap" mass="0.003"/>
    </body>
  </worldbody>
</mujoco>
