# The paper's real-time experiment (IV-B), shortened for a demo: the 249 g vehicle on a circle of
# radius 1.5 m at 0.02 rad/s and 1.2 m height, with the static obstacle of 0.35 m radius and a
# 0.75 m detection zone at (-1.425, -0.02) m.
# A full circle at 0.02 rad/s takes 314 s. The demo flies an arc of 1.6 rad (80 s) through the
# obstacle instead: the start phase is chosen so the leader reaches the obstacle's angle
# (atan2(-0.02, -1.425) = 3.1556 rad) after 40 s: phase = 3.1556 - 40 x 0.02 = 2.3556 rad. The
# start point (-1.06, 1.06) is 1.14 m from the obstacle, outside its field, so take-off and hover
# are undisturbed. The obstacle's "virtual height" is a 2.4 m cylinder standing on the floor.
# Used by lfc-sim (vehicle, onboard attitude gains, obstacles, start point on the ground) and by
# lfcd (the mission's reference and duration).
name: experiment_arc
duration_s: 80
vehicle: quad_249g
gains: default
reference: {type: circle, center_m: [0, 0, 1.2], radius_m: 1.5, rate_radps: 0.02, phase_rad: 2.3556}
obstacles:
  - {position_m: [-1.425, -0.02, 1.2], radius_m: 0.35, zone_radius_m: 0.75, shape: cylinder, height_m: 2.4}
