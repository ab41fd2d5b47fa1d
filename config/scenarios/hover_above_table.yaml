# Hover 0.30 m above a table (a cylinder 1.0 m tall standing on the floor, top at 1.0 m):
# the vertical part of the field lifts the reference to rest above the keep-out.
name: hover_above_table
duration_s: 40
vehicle: ardrone2
reference: {type: hover, position_m: [0, 0, 1.3]}
initial: {position_m: [-1.5, 0, 1.3]}  # flies there: the vehicle does not start in the zone
obstacles:
  - {position_m: [0.1, 0, 0.5], radius_m: 0.6, zone_radius_m: 1.0, height_m: 1.0}
