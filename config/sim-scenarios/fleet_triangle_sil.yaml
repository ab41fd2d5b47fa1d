# The fleet SIL's triangle (scripts/fleet, test lfcd.sil.fleet): fleet_triangle_experiment's three
# vehicles (1.04 m sides, complete graph) on a short arc at experiment_arc_sil's speed, so that the
# whole flight stays short: the paper's circle (radius 1.5 m, 1.2 m) at 0.05 rad/s for 45 s from
# phase 1.6056 rad, past the static obstacle at (-1.425, -0.02) m (the leader reaches its angle
# after 31 s; it ends where experiment_arc_sil ends). The first 12 s keep every slot out of the
# obstacle's zone, so the formation error has a stretch to be measured on (from 5 s); then each
# vehicle's slot L + d_i crosses the zone or passes beside it: the formation opens around it and
# closes again. Offline (2026-12-22): min inter-vehicle distance 0.906 m, formation RMS 0.023 m,
# min clearance 0.471 m, no collision. Every lfcd flies it as its mission (the roster below) and every
# lfc-sim as its scenario, starting at its own slot on the ground (lfc-sim fleet_vehicle: NAME).
# Offline: lfc-scenario --scenario config/sim-scenarios/fleet_triangle_sil.yaml --out DIR.
# With N vehicles other than 3, scripts/fleet writes its own roster (same circle and obstacle).
name: fleet_triangle_sil
duration_s: 45
vehicle: quad_249g
gains: default
reference: {type: circle, center_m: [0, 0, 1.2], radius_m: 1.5, rate_radps: 0.05, phase_rad: 1.6056}
obstacles:
  - {position_m: [-1.425, -0.02, 1.2], radius_m: 0.35, zone_radius_m: 0.75, shape: cylinder, height_m: 2.4}
fleet:
  graph: complete
  vehicles:
    - {name: a, offset_m: [0.6, 0, 0]}
    - {name: b, offset_m: [-0.3, 0.52, 0]}
    - {name: c, offset_m: [-0.3, -0.52, 0]}
