# A sphere hanging 0.5 m above the path (its surface 0.2 m above it): vertical avoidance pushes
# the reference down and under it. With a_z = 0 only the lateral part acted (0.149 m: a
# collision).
name: sphere_above_path
duration_s: 30
vehicle: ardrone2
reference:
  type: waypoints
  points: [{position_m: [-2.5, 0, 1.5]}, {position_m: [2.5, 0, 1.5]}]
  speed_mps: 0.3
obstacles:
  - {position_m: [0, 0, 2.0], radius_m: 0.3, zone_radius_m: 0.8, shape: sphere}
