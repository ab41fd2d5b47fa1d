# The end-to-end test's short version of experiment_arc (for the one-CPU test guest, where the
# whole flight must stay well under 3 minutes): same vehicle, circle, start point and obstacle,
# but the leader moves at 0.05 rad/s (0.075 m/s on the 1.5 m circle, 2.5 x the demo's 0.02 rad/s)
# for 30 s, an arc of 1.5 rad. It reaches the obstacle's angle (3.1556 rad) after 16 s and ends
# at 3.8556 rad, (-1.13, -0.98) m: 1.01 m from the obstacle centre, outside its 0.75 m zone, so
# the vehicle has to fly past the obstacle, not only up to it.
name: experiment_arc_sil
duration_s: 30
vehicle: quad_249g
gains: default
reference: {type: circle, center_m: [0, 0, 1.2], radius_m: 1.5, rate_radps: 0.05, phase_rad: 2.3556}
obstacles:
  - {position_m: [-1.425, -0.02, 1.2], radius_m: 0.35, zone_radius_m: 0.75, shape: cylinder, height_m: 2.4}
