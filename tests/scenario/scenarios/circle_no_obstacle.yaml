# Circle tracking without obstacles (target: RMS error <= 2 cm at steady state).
name: circle_no_obstacle
duration_s: 60
vehicle: ardrone2
reference: {type: circle, center_m: [0, 0, 1.5], radius_m: 1.75, rate_radps: 0.03, phase_rad: 0}
