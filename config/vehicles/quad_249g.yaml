# The paper's experimental quadrotor (IV-B, Table I): X frame, 12.5 cm from the centre of
# gravity to each motor, 249 g, 1.9 N maximum thrust per motor. Those four numbers are from the
# paper's Table I ([T]); the others are not given there and are estimates for a vehicle of this
# size ([E], said so on each line).
name: quad_249g
frame: x
mass_kg: 0.249                        # [T]
inertia_kgm2: [6.0e-4, 6.0e-4, 1.1e-3]  # [E] four ~15 g motor+prop at 0.125 m plus a 0.19 kg core
arm_length_m: 0.125                   # [T]
body_radius_m: 0.19                   # [E] 0.125 + 5 in (127 mm) propeller radius 0.0635
thrust_coeff_N_per_radps2: 2.111e-7   # [E] chosen so that 1.9 N [T] is reached at 3000 rad/s
drag_coeff_Nm_per_radps2: 3.4e-9      # [E] about 0.016 m x the thrust coefficient, typical of small props
motor_time_constant_s: 0.03           # [E] small outrunner with ESC
motor_min_speed_radps: 0.0            # [E]
motor_max_speed_radps: 3000.0         # [E] with the coefficient above: 1.9 N per motor [T]
linear_drag_N_per_mps: 0.03           # [E]
