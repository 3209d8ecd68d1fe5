# The drives of robots/wam7_bh280_biotac.urdf: what URDF has no element for (docs/robot-description.md). palpate
# reads it beside the URDF (same name, .drives.yaml in place of .urdf); each joint by its URDF name.
#
# gravity_m_per_s2: along -z of the base (libbarrett's 9.805).
# coulomb_velocity_scale_rad_per_s: the Coulomb friction of the URDF's <dynamics friction> is smoothed as
#   fc tanh(qdot / scale) (plant/wam_multibody.h says why 0.05).
# cable_damping_ratio: each cable drive's damping, 2 zeta sqrt(k_tangent I_reflected).
# Per joint:
#   reflected_inertia_kg_m2: the rotor's inertia seen at the joint (Barrett AC-02 inertial specifications).
#   The cable law (docs/contact-drive.md): stretch = tau_s / k_hi + t / k_hi + tau0 (1 / k_lo - 1 / k_hi) tanh(t / tau0)
#   for a torque tau = tau_s + t. Fitted (plant/cable_drive_fit.h): k_hi = s tau_cont^2 / (1 N m), k_lo = 0.1 k_hi,
#   tau0 = b tau_cont with s = 1.9623283, b = 0.05697263, so that in the pressing pose with the drives locked the
#   facet deflects 3.8 mm at 1 N and 15.4 mm at 10 N along its normal.
#   cable_stiffness_N_m_per_rad: k_hi, the loaded slope. cable_soft_stiffness_N_m_per_rad: k_lo, the slope at the seat
#   (0 < k_lo <= k_hi). cable_slack_torque_N_m: tau0, the load change that takes up the slack (0: a linear drive).
#   cable_seat_torque_N_m: tau_s, the load the drive is seated at (the gravity torque in the pressing pose).
#   hold_kp_N_m_per_rad, hold_kd_N_m_s_per_rad: libbarrett's joint PD gains (wam7w.conf), which hold the arm after
#     a safe stop.
gravity_m_per_s2: 9.805
coulomb_velocity_scale_rad_per_s: 0.05
cable_damping_ratio: 0.3
joints:
  wam_j1: {reflected_inertia_kg_m2: 0.205, cable_stiffness_N_m_per_rad: 7689.893648908001, cable_soft_stiffness_N_m_per_rad: 768.9893648908001, cable_slack_torque_N_m: 3.566486638, cable_seat_torque_N_m: 0.0, hold_kp_N_m_per_rad: 900, hold_kd_N_m_s_per_rad: 10}
  wam_j2: {reflected_inertia_kg_m2: 0.094, cable_stiffness_N_m_per_rad: 13912.201208812001, cable_soft_stiffness_N_m_per_rad: 1391.2201208812003, cable_slack_torque_N_m: 4.797095446, cable_seat_torque_N_m: -33.00043537, hold_kp_N_m_per_rad: 2500, hold_kd_N_m_s_per_rad: 20}
  wam_j3: {reflected_inertia_kg_m2: 0.094, cable_stiffness_N_m_per_rad: 4925.463656283, cable_soft_stiffness_N_m_per_rad: 492.5463656283, cable_slack_torque_N_m: 2.8543287630000003, cable_seat_torque_N_m: 3.44210478, hold_kp_N_m_per_rad: 600, hold_kd_N_m_s_per_rad: 5}
  wam_j4: {reflected_inertia_kg_m2: 0.0346, cable_stiffness_N_m_per_rad: 1409.4226781920001, cable_soft_stiffness_N_m_per_rad: 140.94226781920003, cable_slack_torque_N_m: 1.5268664840000001, cable_seat_torque_N_m: -5.12793002, hold_kp_N_m_per_rad: 500, hold_kd_N_m_s_per_rad: 2}
  wam_j5: {reflected_inertia_kg_m2: 0.0016, cable_stiffness_N_m_per_rad: 93.42645036300001, cable_soft_stiffness_N_m_per_rad: 9.342645036300002, cable_slack_torque_N_m: 0.39311114700000005, cable_seat_torque_N_m: 0.04926456, hold_kp_N_m_per_rad: 50, hold_kd_N_m_s_per_rad: 0.5}
  wam_j6: {reflected_inertia_kg_m2: 0.0016, cable_stiffness_N_m_per_rad: 93.42645036300001, cable_soft_stiffness_N_m_per_rad: 9.342645036300002, cable_slack_torque_N_m: 0.39311114700000005, cable_seat_torque_N_m: 0.27394171, hold_kp_N_m_per_rad: 50, hold_kd_N_m_s_per_rad: 0.5}
  wam_j7: {reflected_inertia_kg_m2: 0.0003, cable_stiffness_N_m_per_rad: 3.6295224236800006, cable_soft_stiffness_N_m_per_rad: 0.36295224236800006, cable_slack_torque_N_m: 0.07748277680000001, cable_seat_torque_N_m: 9.054e-05, hold_kp_N_m_per_rad: 8, hold_kd_N_m_s_per_rad: 0.05}
