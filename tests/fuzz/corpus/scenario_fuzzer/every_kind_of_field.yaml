modulus_MPa: 1.7
object: lump:4:10
thickness_mm: 25.4
tilt_deg: [10, -5]
offset_mm: [3, -2]
surface_gap_mm: 8
target_force_N: 5
force_rate_N_per_s: 4
hold_s: 1.5
duration_s: 0
seed: 7
patches: 400
dynamics_patches: 200
estimator_frame: P
estimator_pdc_fusion: false
integrator: rk4
rtol: 1.0e-6
atol: 1.0e-7
max_step: 0.001
trace_rate_hz: 100
pac_knot_rate_hz: 500
control_rate_hz: 500
servo_step_deg: 0.05
servo_deadband_counts: 3
align_imbalance: 0.25
align_max_wait_s: 3
force_ki: 20
force_window_s: 0.5
