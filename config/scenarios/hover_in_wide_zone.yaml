# The hover point inside the detection zone of a wide column (0.2 m from its surface, inside
# the keep-out too): the vehicle must settle outside the keep-out and stay still there.
# Evaluated at the vehicle, the field's gradient made it swing 0.25 <-> 0.96 m at 1.4-1.7 s.
name: hover_in_wide_zone
duration_s: 40
vehicle: ardrone2
reference: {type: hover, position_m: [0, 0, 1.5]}
initial: {position_m: [-1.5, 0, 1.5]}  # flies there: the vehicle does not start in the zone
obstacles:
  - {position_m: [1.0, 0.1, 1.5], radius_m: 0.8, zone_radius_m: 1.2}
