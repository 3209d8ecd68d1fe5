# The drives of robots/wam7_bh280_biotac.urdf: what URDF has no element for (docs/robot-description.md). palpate
# reads it beside the URDF (same name, .drives.yaml in place of .urdf); each joint by its URDF name.
#
# gravity_m_per_s2: along -z of the base (libbarrett's 9.805).
# coulomb_velocity_scale_rad_per_s: the Coulomb friction of the URDF's <dynamics friction> is smoothed as
#   fc tanh(qdot / scale) (plant/wam_multibody.h says why 0.05).
# cable_damping_ratio: each cable drive's damping, d = 2 zeta sqrt(k I_reflected).
# Per joint:
#   reflected_inertia_kg_m2: the rotor's inertia seen at the joint (Barrett AC-02 inertial specifications).
#   cable_stiffness_N_m_per_rad: the cable between rotor and link, at the joint; k = s tau_cont^2 / (1 N m) with
#     s = 0.663115 fitted so that 10 N along the facet normal in the pressing pose deflects the facet 13.5 mm
#     (plant/cable_drive_fit.h).
#   hold_kp_N_m_per_rad, hold_kd_N_m_s_per_rad: libbarrett's joint PD gains (wam7w.conf), which hold the arm after
#     a safe stop.
gravity_m_per_s2: 9.805
coulomb_velocity_scale_rad_per_s: 0.05
cable_damping_ratio: 0.3
joints:
  wam_j1: {reflected_inertia_kg_m2: 0.205, cable_stiffness_N_m_per_rad: 2598.5885374, hold_kp_N_m_per_rad: 900, hold_kd_N_m_s_per_rad: 10}
  wam_j2: {reflected_inertia_kg_m2: 0.094, cable_stiffness_N_m_per_rad: 4701.2466286, hold_kp_N_m_per_rad: 2500, hold_kd_N_m_s_per_rad: 20}
  wam_j3: {reflected_inertia_kg_m2: 0.094, cable_stiffness_N_m_per_rad: 1664.42528115, hold_kp_N_m_per_rad: 600, hold_kd_N_m_s_per_rad: 5}
  wam_j4: {reflected_inertia_kg_m2: 0.0346, cable_stiffness_N_m_per_rad: 476.2757176, hold_kp_N_m_per_rad: 500, hold_kd_N_m_s_per_rad: 2}
  wam_j5: {reflected_inertia_kg_m2: 0.0016, cable_stiffness_N_m_per_rad: 31.57090515, hold_kp_N_m_per_rad: 50, hold_kd_N_m_s_per_rad: 0.5}
  wam_j6: {reflected_inertia_kg_m2: 0.0016, cable_stiffness_N_m_per_rad: 31.57090515, hold_kp_N_m_per_rad: 50, hold_kd_N_m_s_per_rad: 0.5}
  wam_j7: {reflected_inertia_kg_m2: 0.0003, cable_stiffness_N_m_per_rad: 1.226497504, hold_kp_N_m_per_rad: 8, hold_kd_N_m_s_per_rad: 0.05}
