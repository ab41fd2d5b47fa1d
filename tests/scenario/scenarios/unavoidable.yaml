# An obstacle at 10 m/s straight through the hover point: faster than the vehicle can move, so
# the run must report collision: true (and stay finite), not crash.
name: unavoidable
duration_s: 8
vehicle: ardrone2
reference: {type: hover, position_m: [0, 0, 1.5]}
obstacles:
  - {position_m: [30.0, 0, 1.5], velocity_mps: [-10.0, 0, 0], radius_m: 0.35, zone_radius_m: 0.75}
