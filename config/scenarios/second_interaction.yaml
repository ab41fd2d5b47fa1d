# The paper's second interaction (IV-A-2: "the LFC protocol commanded an avoidance getting ahead
# of the obstacle instead of retarding the ideal trajectory"): on the circle, an obstacle comes
# from behind the vehicle along its direction of travel, faster than it, and the reference gets
# ahead of the leader to let it pass, then falls back onto it.
name: second_interaction
duration_s: 50
vehicle: ardrone2
reference: {type: circle, center_m: [0, 0, 1.5], radius_m: 1.75, rate_radps: 0.1, phase_rad: 0}
# The leader passes (0, 1.75) at t = 15.7 s heading -x at 0.175 m/s; the column runs along the
# tangent y = 1.85 at -0.4 m/s and reaches x = 0 at t = 15.7 s, from behind.
obstacles:
  - {position_m: [6.28, 1.85, 1.5], velocity_mps: [-0.4, 0, 0], radius_m: 0.35, zone_radius_m: 0.75}
