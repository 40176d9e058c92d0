<!-- stereo_rt100 cell ([Stereo-RT100]): UMI RT100 beside a table, a Triclops stereo camera at the
     robot's right looking down at a 40 mm checkerboard with a 63 mm cube and a 80 mm x 120 mm
     cylinder.

     The paper gives the objects and the board, not the camera pose; this scene puts the camera
     0.40 m above the table, 0.45 m to the side of the board, tilted 41.6 deg down (the tilt and
     height are what the v-disparity ground plane d = P1 y + P2 depends on). Triclops images are
     320x240 mono8; fovy 45 deg here (f = 289.7 px), baseline set by the node (default 0.10 m).
     Board coordinates (mm) as in the paper's error analysis: origin at the board corner at
     world (0.25, -0.16, 0.75), x along world x, y along world y. -->
<mujoco model="stereo_rt100">
  <compiler angle="degree" texturedir="textures"/>
  <option timestep="0.002"/>
  <statistic extent="1" center="0.35 0 0.75"/>
  <visual>
    <global offwidth="320" offheight="240"/>
    <quality offsamples="0"/>
    <map znear="0.05" zfar="10"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.2 0.2 0.2" specular="0 0 0"/>
  </visual>
  <asset>
    <texture name="speckle" type="cube" file="speckle.png"/>
    <material name="speckle_cube" texture="speckle" specular="0.05"/>
    <!-- the cylinder wears the wood grain: the SIFT database must tell it from the speckled cube -->
    <texture name="wood" type="cube" file="wood.png"/>
    <material name="wood_cylinder" texture="wood" specular="0.05"/>
    <!-- texuniform repeat 25 on a plane gives 40 mm squares (measured in a top view) -->
    <texture name="board" type="2d" builtin="checker" rgb1="0.05 0.05 0.05" rgb2="0.95 0.95 0.95" width="64" height="64"/>
    <material name="board" texture="board" texrepeat="25 25" texuniform="true"/>
    <texture name="table" type="2d" builtin="flat" rgb1="0.55 0.5 0.45" mark="random" random="0.05" markrgb="0.4 0.37 0.33"
             width="256" height="256"/>
    <material name="table" texture="table" texrepeat="4 4"/>
    <material name="floor" rgba="0.35 0.35 0.37 1"/>
    <material name="dark" rgba="0.15 0.15 0.17 1"/>
    <!-- the calibration board (8x5 inner corners, 25 mm squares: 7 px and more in the Triclops' 320x240 views) -->
    <texture name="calibration_board" type="2d" file="calibration_board.png"/>
    <material name="calibration_board" texture="calibration_board" specular="0" shininess="0"/>
  </asset>
  <!-- the UMI RT100 + two-finger gripper (plugins/arms/models, generated from the DH table) -->
  <include file="../../arms/models/rt100_gripper_defs.xml"/>
  <custom>
    <!-- the RT100 starts with the column at 0.3 m and the arm folded back, out of the camera's view -->
    <numeric name="qpos:rt100_zed" data="0.3"/>
    <numeric name="qpos:rt100_shoulder" data="1.2"/>
    <numeric name="qpos:rt100_elbow" data="2.0"/>
  </custom>
  <worldbody>
    <!-- a view of the whole cell for pictures (docs/images); no graph uses it -->
    <camera name="overview" pos="1.15 -0.95 1.4" xyaxes="0.72595 0.68774 -0.00000 -0.28664 0.30256 0.90901" fovy="50"/>
    <light name="ceiling" pos="0.3 0 2.2" dir="0 0 -1" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1" castshadow="false"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="floor"/>
    <body name="table" pos="0.35 0 0">
      <geom name="table_top" type="box" pos="0 0 0.735" size="0.5 0.4 0.015" material="table"/>
      <geom type="box" pos="0 0 0.36" size="0.04 0.04 0.36" material="dark"/>
    </body>
    <!-- the 9 x 7 checkerboard of 40 mm squares, a visual layer 0.2 mm above the table top -->
    <geom name="checkerboard" type="plane" pos="0.39 0.02 0.7502" size="0.14 0.18 0.01" material="board"
          contype="0" conaffinity="0"/>

    <!-- ARM ATTACH POINT: the RT100 column base on the table edge, with the arm model included. -->
    <body name="rt100_base" pos="0 0 0.75">
      <include file="../../arms/models/rt100_gripper_body.xml"/>
    </body>

    <!-- Triclops stereo head: the left (reference) camera; the node adds the right one. -->
    <camera name="triclops" pos="0.35 -0.45 1.15" xyaxes="1 0 0 0 0.66436 0.74741" fovy="45"/>

    <!-- 63 mm cube at board (40, 80) mm; cylinder r = 40 mm, h = 120 mm at board (80, 200) mm -->
    <body name="obj_cube" pos="0.29 -0.08 0.7815">
      <freejoint/>
      <geom type="box" size="0.0315 0.0315 0.0315" material="speckle_cube" mass="0.15"/>
    </body>
    <body name="obj_cylinder" pos="0.33 0.04 0.81">
      <freejoint/>
      <geom type="cylinder" size="0.04 0.06" material="wood_cylinder" mass="0.2"/>
    </body>
    <!-- the calibration board (11 x 8 squares of 25 mm with the margin), parked under the floor;
         resource sim_board_motion moves it in front of the camera (graphs/calibration/) -->
    <body name="calibration_board" mocap="true" pos="0 0 -1">
      <geom name="calibration_board" type="box" size="0.1375 0.1000 0.002" material="calibration_board" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
</mujoco>
