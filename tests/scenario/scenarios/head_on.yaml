# An obstacle approaching exactly along the line through the hover point (the degenerate case of
# a purely radial field: the tie-break of the lateral term decides the side).
name: head_on
duration_s: 50
vehicle: ardrone2
reference: {type: hover, position_m: [0, 0, 1.5]}
obstacles:
  - {position_m: [2.0, 0, 1.5], velocity_mps: [-0.1, 0, 0], radius_m: 0.35, zone_radius_m: 0.75}
