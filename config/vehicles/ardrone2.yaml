# Parrot AR.Drone 2.0 with the indoor hull, the vehicle the paper simulates (IV-A, its ref. [22]).
# Sources of each number:
#  [P]  Parrot AR.Drone 2.0 product specifications: 420 g with the indoor hull, 380 g with
#       the outdoor hull; 4 inrunner brushless motors, 14.5 W, 28500 rpm, geared to the props.
#  [L]  Q. Li, "Grey-box system identification of a quadrotor unmanned aerial vehicle",
#       MSc thesis, TU Delft, 2014 (identified AR.Drone 2.0 model): m = 0.429 kg,
#       Ixx = 2.237568e-3, Iyy = 2.985236e-3, Izz = 4.80374e-3 kg m^2, arm l = 0.1785 m,
#       thrust coefficient 8.048e-6 N/(rad/s)^2, drag torque coefficient 2.423e-7 N m/(rad/s)^2.
#       (Quoted from the literature as recalled for this file; the offline search available
#       when it was written did not return the thesis text, so re-check against it before
#       relying on the digits.)
#  [E]  Estimate made for this file, not from a publication (said so on the line).
name: ardrone2
frame: x
mass_kg: 0.429                        # [L]; [P] gives 0.420 with the indoor hull
inertia_kgm2: [2.237568e-3, 2.985236e-3, 4.80374e-3]   # [L]
arm_length_m: 0.1785                  # [L] centre to motor axis
body_radius_m: 0.28                   # [E] arm 0.1785 + propeller radius ~0.10 (about 8 in props)
thrust_coeff_N_per_radps2: 8.048e-6   # [L]
drag_coeff_Nm_per_radps2: 2.423e-7    # [L]
motor_time_constant_s: 0.05           # [E] geared inrunner, first-order lag
motor_min_speed_radps: 0.0            # [E]
motor_max_speed_radps: 600.0          # [E] gives 2.9 N per rotor, thrust/weight about 2.75
linear_drag_N_per_mps: 0.05           # [E] small isotropic air drag
