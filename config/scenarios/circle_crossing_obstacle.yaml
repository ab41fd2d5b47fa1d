# Paper IV-A-2: circle of radius 1.75 m at 0.03 rad/s, height 1.5 m (as in IV-A-1), with an
# obstacle starting at (2.1, 2.1) m moving at the same rate on both axes.
# Ambiguity: "the same speed as the previous scenario" is read as 0.1 m/s along the diagonal
# (-0.0707 m/s per axis). With these numbers the obstacle meets the vehicle once, near t = 12 s
# (the paper's first interaction, 11.4 s); its second interaction at 31.6 s "at 3/4 of the
# cycle" is not consistent with 0.03 rad/s (3/4 of a cycle takes 157 s), so only the first is
# reproduced. The obstacle has left the circle by t = 50 s.
name: circle_crossing_obstacle
duration_s: 80
vehicle: ardrone2
gains: default
reference: {type: circle, center_m: [0, 0, 1.5], radius_m: 1.75, rate_radps: 0.03, phase_rad: 0}
obstacles:
  - {position_m: [2.1, 2.1, 1.5], velocity_mps: [-0.0707, -0.0707, 0], radius_m: 0.35, zone_radius_m: 0.75}
