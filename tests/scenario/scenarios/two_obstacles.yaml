# Two obstacles crossing near the hover point from perpendicular directions, 4 s apart.
name: two_obstacles
duration_s: 55
vehicle: ardrone2
reference: {type: hover, position_m: [0, 0, 1.5]}
obstacles:
  - {position_m: [2.0, 0.2, 1.5], velocity_mps: [-0.1, 0, 0], radius_m: 0.35, zone_radius_m: 0.75}
  - {position_m: [-0.2, 2.4, 1.5], velocity_mps: [0, -0.1, 0], radius_m: 0.35, zone_radius_m: 0.75, shape: sphere}
