<!-- ToF test: a 0.2 x 0.2 x 0.1 m box centred under a camera 1 m above a flat table (top at z = 0).
     Seen from straight above the box's sides are invisible, so every range between the box top
     and the table is a mixed pixel, not a real surface. -->
<mujoco model="tof_box">
  <option timestep="0.002" gravity="0 0 0"/>
  <statistic extent="1"/>
  <visual><map znear="0.05" zfar="10"/><quality offsamples="0"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.4 0.4 0.4" specular="0 0 0"/></visual>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" diffuse="0.3 0.3 0.3" castshadow="false"/>
    <geom name="table" type="box" pos="0 0 -0.02" size="2 2 0.02" rgba="0.9 0.9 0.9 1"/>
    <body name="obj_box" pos="0 0 0.05">
      <geom type="box" size="0.1 0.1 0.05" rgba="0.6 0.6 0.6 1"/>
    </body>
    <camera name="tof" pos="0 0 1" xyaxes="1 0 0 0 1 0" fovy="34.6"/>
  </worldbody>
</mujoco>
