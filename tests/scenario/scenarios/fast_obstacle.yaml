# An obstacle at 0.5 m/s (five times the paper's) passing 0.1 m beside the hover point.
name: fast_obstacle
duration_s: 30
vehicle: ardrone2
reference: {type: hover, position_m: [0, 0, 1.5]}
obstacles:
  - {position_m: [4.0, 0.1, 1.5], velocity_mps: [-0.5, 0, 0], radius_m: 0.35, zone_radius_m: 0.75}
