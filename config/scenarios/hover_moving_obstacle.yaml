# Paper IV-A-1: hover at (0, 0, 1.5) m, an obstacle with a 750 mm detection zone on a straight
# path from X = 1750 mm, Y = 1500 mm at the same height.
# Ambiguity: "100 mm/s" is read as the speed (0.1 m/s along the diagonal, -0.0707 m/s per axis),
# as in the issue's example; the starting coordinates differ so the approach is not exactly 45
# degrees through the hover point (the paper's stated intent). The obstacle radius is not given
# for IV-A; we use the experiment's 350 mm. Cylinder without height: a vertical column.
name: hover_moving_obstacle
duration_s: 60
vehicle: ardrone2
gains: default
reference: {type: hover, position_m: [0, 0, 1.5]}
initial: {position_m: [0, 0, 1.5]}
obstacles:
  - {position_m: [1.75, 1.5, 1.5], velocity_mps: [-0.0707, -0.0707, 0], radius_m: 0.35, zone_radius_m: 0.75}
