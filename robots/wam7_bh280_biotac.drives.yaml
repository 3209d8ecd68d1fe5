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
#   for a torque tau = tau_s + t; with k_lo = k_hi or tau0 = 0 it is the linear spring tau = k_hi stretch.
#   These drives are linear: k = s tau_cont^2 / (1 N m) with s = 0.663115 fitted so that 10 N along the facet normal
#   in the pressing pose deflects the facet 13.5 mm with the drives locked (plant/cable_drive_fit.h).
#   cable_stiffness_N_m_per_rad: k_hi, the loaded slope. cable_soft_stiffness_N_m_per_rad: k_lo, the slope at the seat
#   (0 < k_lo <= k_hi). cable_slack_torque_N_m: tau0, the load change that takes up the slack (0: a linear drive).
#   cable_seat_torque_N_m: tau_s, the load the drive is seated at. docs/contact-drive.md lists the soft-seat numbers.
#   hold_kp_N_m_per_rad, hold_kd_N_m_s_per_rad: libbarrett's joint PD gains (wam7w.conf), which hold the arm after
#     a safe stop.
gravity_m_per_s2: 9.805
coulomb_velocity_scale_rad_per_s: 0.05
cable_damping_ratio: 0.3
joints:
  wam_j1: {reflected_inertia_kg_m2: 0.205, cable_stiffness_N_m_per_rad: 2598.5885374, cable_soft_stiffness_N_m_per_rad: 2598.5885374, cable_slack_torque_N_m: 0, cable_seat_torque_N_m: 0, hold_kp_N_m_per_rad: 900, hold_kd_N_m_s_per_rad: 10}
  wam_j2: {reflected_inertia_kg_m2: 0.094, cable_stiffness_N_m_per_rad: 4701.2466286, cable_soft_stiffness_N_m_per_rad: 4701.2466286, cable_slack_torque_N_m: 0, cable_seat_torque_N_m: 0, hold_kp_N_m_per_rad: 2500, hold_kd_N_m_s_per_rad: 20}
  wam_j3: {reflected_inertia_kg_m2: 0.094, cable_stiffness_N_m_per_rad: 1664.42528115, cable_soft_stiffness_N_m_per_rad: 1664.42528115, cable_slack_torque_N_m: 0, cable_seat_torque_N_m: 0, hold_kp_N_m_per_rad: 600, hold_kd_N_m_s_per_rad: 5}
  wam_j4: {reflected_inertia_kg_m2: 0.0346, cable_stiffness_N_m_per_rad: 476.2757176, cable_soft_stiffness_N_m_per_rad: 476.2757176, cable_slack_torque_N_m: 0, cable_seat_torque_N_m: 0, hold_kp_N_m_per_rad: 500, hold_kd_N_m_s_per_rad: 2}
  wam_j5: {reflected_inertia_kg_m2: 0.0016, cable_stiffness_N_m_per_rad: 31.57090515, cable_soft_stiffness_N_m_per_rad: 31.57090515, cable_slack_torque_N_m: 0, cable_seat_torque_N_m: 0, hold_kp_N_m_per_rad: 50, hold_kd_N_m_s_per_rad: 0.5}
  wam_j6: {reflected_inertia_kg_m2: 0.0016, cable_stiffness_N_m_per_rad: 31.57090515, cable_soft_stiffness_N_m_per_rad: 31.57090515, cable_slack_torque_N_m: 0, cable_seat_torque_N_m: 0, hold_kp_N_m_per_rad: 50, hold_kd_N_m_s_per_rad: 0.5}
  wam_j7: {reflected_inertia_kg_m2: 0.0003, cable_stiffness_N_m_per_rad: 1.226497504, cable_soft_stiffness_N_m_per_rad: 1.226497504, cable_slack_torque_N_m: 0, cable_seat_torque_N_m: 0, hold_kp_N_m_per_rad: 8, hold_kd_N_m_s_per_rad: 0.05}
