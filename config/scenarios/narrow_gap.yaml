# A gate narrower than the vehicle: two columns whose surfaces are 0.40 m apart (the AR.Drone
# is 0.56 m wide; the keep-out needs 2 x 0.38 m), the leader flying straight through it at
# 0.3 m/s and on to x = 3 m. The passage is closed: the vehicle holds before the gate instead of
# being dragged through it by the leader's pull.
name: narrow_gap
duration_s: 40
vehicle: ardrone2
reference:
  type: waypoints
  points: [{position_m: [-2, 0, 1.5]}, {position_m: [3, 0, 1.5]}]
  speed_mps: 0.3
obstacles:
  - {position_m: [0, -0.55, 1.5], radius_m: 0.35, zone_radius_m: 0.75}
  - {position_m: [0, 0.55, 1.5], radius_m: 0.35, zone_radius_m: 0.75}
