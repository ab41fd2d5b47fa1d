# A static obstacle parked exactly on the circle, reached by the leader at t = 20 s.
name: parked_on_path
duration_s: 60
vehicle: ardrone2
reference: {type: circle, center_m: [0, 0, 1.5], radius_m: 1.75, rate_radps: 0.03, phase_rad: 0}
obstacles:
  - {position_m: [1.444335, 0.988124, 1.5], radius_m: 0.35, zone_radius_m: 0.75}
