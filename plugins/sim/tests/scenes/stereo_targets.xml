<!-- Stereo test: white, self-lit 4 cm squares facing a camera that looks straight down from
     z = 1, at depths 0.5, 0.7 and 0.9 m, on a black floor. Fronto-parallel squares project to
     squares, so a blob's centroid is the projection of the square's centre in both views. -->
<mujoco model="stereo_targets">
  <option timestep="0.002" gravity="0 0 0"/>
  <statistic extent="1"/>
  <visual><map znear="0.05" zfar="10"/><quality offsamples="0"/>
    <headlight ambient="0 0 0" diffuse="0 0 0" specular="0 0 0"/></visual>
  <asset><material name="white" rgba="1 1 1 1" emission="1" specular="0"/></asset>
  <worldbody>
    <geom name="floor" type="plane" size="3 3 0.1" rgba="0 0 0 1"/>
    <body name="obj_near" pos="0.06 0.1 0.5"><geom type="box" size="0.02 0.02 0.001" material="white"/></body>
    <body name="obj_mid" pos="0.06 0 0.3"><geom type="box" size="0.02 0.02 0.001" material="white"/></body>
    <body name="obj_far" pos="0.03 -0.12 0.1"><geom type="box" size="0.02 0.02 0.001" material="white"/></body>
    <camera name="stereo" pos="0 0 1" xyaxes="1 0 0 0 1 0" fovy="45"/>
  </worldbody>
</mujoco>
