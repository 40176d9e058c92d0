<!-- Grasp outcome test: a mocap "gripper" holds obj_held (weld) and lifts it 0.1 m between 0.2 s
     and 0.5 s; obj_left stays on the table (a scripted miss, as if the gripper closed on air). -->
<mujoco model="lift">
  <option timestep="0.002"/>
  <statistic extent="1"/>
  <visual><map znear="0.05" zfar="10"/><quality offsamples="0"/></visual>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="table" type="box" pos="0 0 -0.02" size="1 1 0.02" rgba="0.8 0.8 0.8 1"/>
    <body name="gripper" mocap="true" pos="0 0 0.07"><geom type="box" size="0.03 0.03 0.01" contype="0" conaffinity="0" rgba="0.2 0.2 0.2 1"/></body>
    <body name="obj_held" pos="0 0 0.025"><freejoint/><geom type="box" size="0.025 0.025 0.025" mass="0.1" rgba="1 0 0 1"/></body>
    <body name="obj_left" pos="0.2 0 0.025"><freejoint/><geom type="box" size="0.025 0.025 0.025" mass="0.1" rgba="0 0 1 1"/></body>
    <camera name="top" pos="0.1 0 1" xyaxes="1 0 0 0 1 0" fovy="45"/>
  </worldbody>
  <equality><weld body1="obj_held" body2="gripper" solref="0.005 1"/></equality>
  <custom><numeric name="waypoints:gripper" data="0 0 0 0.07  0.2 0 0 0.07  0.5 0 0 0.17  10 0 0 0.17"/></custom>
</mujoco>
