# Paper IV-B: the 249 g vehicle on a circle of radius 1.5 m at 0.02 rad/s and 1.2 m height, a
# static obstacle of 350 mm radius with a 750 mm detection zone at (-1.425, -0.02) m.
# Choices: the paper says the interaction happened at about 55 s; the start phase is chosen so
# the leader reaches the obstacle's angle then (phase = pi - 55 x 0.02 = 2.0416 rad). The
# "virtual height" commanded above the short physical obstacle is modelled as a 2.4 m cylinder
# standing on the floor (centre at 1.2 m), taller than the flight height.
name: experiment_static_obstacle
duration_s: 110
vehicle: quad_249g
gains: default
reference: {type: circle, center_m: [0, 0, 1.2], radius_m: 1.5, rate_radps: 0.02, phase_rad: 2.0416}
obstacles:
  - {position_m: [-1.425, -0.02, 1.2], radius_m: 0.35, zone_radius_m: 0.75, shape: cylinder, height_m: 2.4}
