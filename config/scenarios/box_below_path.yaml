# A box (a 1.2 m cylinder standing on the floor, top at 1.2 m) under a path flown at 1.5 m:
# vertical avoidance lifts the reference over it.
name: box_below_path
duration_s: 30
vehicle: ardrone2
reference:
  type: waypoints
  points: [{position_m: [-2.5, 0, 1.5]}, {position_m: [2.5, 0, 1.5]}]
  speed_mps: 0.3
obstacles:
  - {position_m: [0, 0.05, 0.6], radius_m: 0.4, zone_radius_m: 0.8, height_m: 1.2}
