# A fast figure eight (lemniscate of Gerono, 1.7 m/s through the centre) whose path runs through a
# static column: the reference must brake and go around at speed.
name: lemniscate_through_column
duration_s: 39   # ends 5.9 s after the fifth pass (the sixth would start at 39.75 s)
vehicle: ardrone2
reference: {type: lemniscate, center_m: [0, 0, 1.5], half_width_m: 1.5, rate_radps: 0.8, phase_rad: 0}
obstacles:
  - {position_m: [1.06, 0.75, 1.5], radius_m: 0.2, zone_radius_m: 0.6}
