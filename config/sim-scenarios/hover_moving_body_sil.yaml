# The SIL flight of a moving obstacle seen only as a mocap body (tests/lfcd/e2e/check_flight.sh
# body_obstacle): the 249 g vehicle holds a hover point at the takeoff height while a 0.35 m
# column with the experiment's 0.75 m detection zone crosses in front of it at 0.12 m/s, its axis
# passing 0.4 m from the hover point. Without avoidance the vehicle (body radius 0.19 m) would
# touch it: 0.4 - 0.35 = 0.05 m of clearance. lfc-sim publishes the column as a PoseStamped on
# rt/vrpn_mocap/obstacle1/pose only, and starts its motion when the mission starts
# (obstacles_clock: command, `obstacles_start`): from x = 1.5 m its zone reaches the hover point
# about 7 s later, its axis passes it at 12.5 s, and the zone has left it at 18 s, 12 s before
# the 30 s mission ends. The start point, the hover point's (0, 0), is 1.55 m from it.
# Offline (lfc-scenario, the column moving from t = 0): the vehicle steps aside to -y, min
# clearance 0.494 m at 11.2 s, max deviation 0.45 m, tilt 0.5 deg, back at the point 3.4 s after
# the zone has passed.
name: hover_moving_body_sil
duration_s: 30
vehicle: quad_249g
gains: default
reference: {type: hover, position_m: [0, 0, 1.2]}
obstacles:
  - {position_m: [1.5, 0.4, 1.2], velocity_mps: [-0.12, 0, 0], radius_m: 0.35, zone_radius_m: 0.75, shape: cylinder, height_m: 2.4}
