# Two columns converging on a hovering vehicle from +x and -x at 0.1 m/s each, exactly
# symmetric: they meet on the hover point at t = 17.5 s. Decided per obstacle, their sideways
# pushes cancelled and the vehicle was crushed between them (clearance -0.35 m); decided
# together, both push to the same side (+y: the preferred side of a hovering leader).
name: converging_pair
duration_s: 45
vehicle: ardrone2
reference: {type: hover, position_m: [0, 0, 1.5]}
obstacles:
  - {position_m: [-1.75, 0, 1.5], velocity_mps: [0.1, 0, 0], radius_m: 0.35, zone_radius_m: 0.75}
  - {position_m: [1.75, 0, 1.5], velocity_mps: [-0.1, 0, 0], radius_m: 0.35, zone_radius_m: 0.75}
