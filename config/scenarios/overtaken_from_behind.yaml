# An obstacle overtaking the vehicle from behind at 0.9 m/s relative: the leader flies +x at
# 0.3 m/s, the column follows the same line at 1.2 m/s. The fixed zone alone was too small for
# that closing speed (clearance 0.19 m); the keep-out barrier brakes in time.
name: overtaken_from_behind
duration_s: 30
vehicle: ardrone2
reference:
  type: waypoints
  points: [{position_m: [-2, 0, 1.5]}, {position_m: [5, 0, 1.5]}]
  speed_mps: 0.3
obstacles:
  - {position_m: [-8, 0.05, 1.5], velocity_mps: [1.2, 0, 0], radius_m: 0.35, zone_radius_m: 0.75}
