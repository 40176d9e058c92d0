# Frames of the table and the cube on it (included by ur5_table.yaml).
frames:
  - {parent: world, child: table, translation: [1, 0, 0]}
  - {parent: table, child: cube, translation: [0, 0.5, 0.8], quaternion: [0, 0, 0.7071067811865476, 0.7071067811865476]}
