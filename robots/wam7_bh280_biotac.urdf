<?xml version="1.0"?>
<!--
  The Barrett WAM 7-DOF arm with a BH8-280 hand, one finger (F3, joints held open) and a BioTac on its distal link:
  palpate's built-in robot (systems/robot/wam_parameters.cc, DefaultWamConfig) written as a URDF. tests/robot checks
  that the model built from this file equals the built-in one. What URDF has no element for (reflected rotor
  inertias, cable stiffness and damping, gravity, the hold gains) is in wam7_bh280_biotac.drives.yaml beside it.
  docs/robot-description.md describes the form palpate reads; the option robot of press,
  experiment, sweep and deploy (and the scenario field robot) load another file.

  Frames. wam_base is the arm base, frame 0 (the shoulder, where the J1 and J2 axes meet; gravity along -z).
  Each arm link's frame is the standard-DH frame before its joint turned by the joint, L_i = F_(i-1) Rz(q_i), so
  every joint turns about its own z axis and joint i+1's origin is the fixed part of DH row i,
  Tz(d_i) Tx(a_i) Rx(alpha_i): xyz="a_i 0 d_i" rpy="alpha_i 0 0". wam_tool_plate is DH frame 7.

  Sources. DH rows: libbarrett config/wam7w.conf kinematics.moving (d7 = 0.0609; the manual says 0.060).
  Position limits: Barrett WAM User Manual Table 6 and libbarrett autotension.conf jp_stop_*. Effort: each
  drive's continuous joint torque (motor continuous torque times the transmission ratios), the torque palpate's
  limiter holds the commands to. Velocity: 2 rad/s, as in jhu-lcsr/barrett_model (not enforced in simulation).
  Dynamics: viscous (damping, N m s/rad) and Coulomb (friction, N m) joint friction identified by Sousa and
  Cortesao (IJRR 2014). Link inertias: libbarrett wam7w.conf (the SolidWorks products of inertia turned into tensor
  elements), mass, centre of mass and inertia about it in DH frame i: the <inertial> rpy is alpha_i, so the
  inertia numbers are the published ones.
-->
<robot name="wam7_bh280_biotac">
  <link name="wam_base"/>
  <joint name="wam_j1" type="revolute">
    <parent link="wam_base"/>
    <child link="wam_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="62.6" velocity="2"/>
    <dynamics damping="1.648" friction="1.605"/>
  </joint>
  <link name="wam_link1">
    <inertial>
      <origin xyz="-0.00443 -0.00066 -0.12189" rpy="-1.570796326794897 0 0"/>
      <mass value="10.7677"/>
      <inertia ixx="0.13488033" ixy="0.00213041" ixz="0.00012485" iyy="0.11328369" iyz="-0.00068555" izz="0.0904633"/>
    </inertial>
  </link>
  <joint name="wam_j2" type="revolute">
    <parent link="wam_link1"/>
    <child link="wam_link2"/>
    <origin xyz="0 0 0" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="84.2" velocity="2"/>
    <dynamics damping="2.364" friction="0.5332"/>
  </joint>
  <link name="wam_link2">
    <inertial>
      <origin xyz="-0.00237 -0.01542 0.03106" rpy="1.570796326794897 0 0"/>
      <mass value="3.8749"/>
      <inertia ixx="0.02140958" ixy="-0.00027172" ixz="-2.461e-05" iyy="0.01377875" iyz="0.0018192" izz="0.01558906"/>
    </inertial>
  </link>
  <joint name="wam_j3" type="revolute">
    <parent link="wam_link2"/>
    <child link="wam_link3"/>
    <origin xyz="0 0 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="50.1" velocity="2"/>
    <dynamics damping="0.8111" friction="0.3718"/>
  </joint>
  <link name="wam_link3">
    <inertial>
      <origin xyz="0.00674 3e-05 0.34249" rpy="-1.570796326794897 0 0"/>
      <mass value="1.8023"/>
      <inertia ixx="0.05911077" ixy="0.00249612" ixz="-7.38e-06" iyy="0.0032455" iyz="1.767e-05" izz="0.05927043"/>
    </inertial>
  </link>
  <joint name="wam_j4" type="revolute">
    <parent link="wam_link3"/>
    <child link="wam_link4"/>
    <origin xyz="0.045 0 0.55" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="3.1" effort="26.8" velocity="2"/>
    <dynamics damping="0.6005" friction="0.6417"/>
  </joint>
  <link name="wam_link4">
    <inertial>
      <origin xyz="-0.03946592 -0.11927695 6.822e-05" rpy="1.570796326794897 0 0"/>
      <mass value="2.17266212"/>
      <inertia ixx="0.01067491" ixy="-4.503e-05" ixz="0.00135557" iyy="0.01058659" iyz="0.00011002" izz="0.00282036"/>
    </inertial>
  </link>
  <joint name="wam_j5" type="revolute">
    <parent link="wam_link4"/>
    <child link="wam_link5"/>
    <origin xyz="-0.045 0 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.76" upper="1.24" effort="6.9" velocity="2"/>
    <dynamics damping="0.1387" friction="0.03627"/>
  </joint>
  <link name="wam_link5">
    <inertial>
      <origin xyz="5.483e-05 0.00148493 0.27113714" rpy="-1.570796326794897 0 0"/>
      <mass value="0.35655692"/>
      <inertia ixx="0.00037112" ixy="8e-08" ixz="3e-08" iyy="0.00019434" iyz="1.613e-05" izz="0.00038209"/>
    </inertial>
  </link>
  <joint name="wam_j6" type="revolute">
    <parent link="wam_link5"/>
    <child link="wam_link6"/>
    <origin xyz="0 0 0.3" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" effort="6.9" velocity="2"/>
    <dynamics damping="0.1344" friction="0.07144"/>
  </joint>
  <link name="wam_link6">
    <inertial>
      <origin xyz="-5.923e-05 -0.02419052 -0.01686123" rpy="1.570796326794897 0 0"/>
      <mass value="0.40915886"/>
      <inertia ixx="0.00054889" ixy="-1.9e-07" ixz="1e-07" iyy="0.00023846" iyz="4.43e-05" izz="0.00045133"/>
    </inertial>
  </link>
  <joint name="wam_j7" type="revolute">
    <parent link="wam_link6"/>
    <child link="wam_link7"/>
    <origin xyz="0 0 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1.36" velocity="2"/>
    <dynamics damping="0.05625" friction="0.01253"/>
  </joint>
  <link name="wam_link7">
    <inertial>
      <origin xyz="0.00014836 7.252e-05 0.05754815" rpy="0 0 0"/>
      <mass value="0.0754827"/>
      <inertia ixx="3.911e-05" ixy="-1.9e-07" ixz="0" iyy="3.877e-05" iyz="0" izz="7.614e-05"/>
    </inertial>
  </link>
  <joint name="wam_tool_plate_joint" type="fixed">
    <parent link="wam_link7"/>
    <child link="wam_tool_plate"/>
    <origin xyz="0 0 0.0609" rpy="0 0 0"/>
  </joint>
  <link name="wam_tool_plate"/>
  <!--
    The tool, welded to the tool plate (every joint below is fixed). hand: the BH8-280 palm frame (Barrett's "W")
    on the tool plate. Its mass is the measured 0.664 kg hand base (Barrett's palm-with-pad inertia scaled to it)
    plus the two unmodelled fingers (0.179 kg each) and the modelled finger's spread knuckle as point masses at
    their inner-link joints. finger_inner and finger_distal: F3's links at TH2 = 0 and TH3 = PHI3 = 42 deg
    (Barrett's modified-DH finger table: Aw 25, A1 50, A2 70, A3 50, Dw 76, D3 9.5 mm), the 179 g finger split as
    the jhu URDF splits it, each a uniform rod of radius 10 mm. biotac: the BioTac's electrode frame B (origin at
    the tip hemisphere's centre, +x toward the tip, -z toward the pad), on the distal link's axis 20 mm beyond the
    finger's tip frame, its pad facing the grasping side (chosen: no drawing of this mount is published); 30 g, a
    uniform cylinder of the skin's outer radius (6.68 mm) over its 28 mm length. facet: the flat facet's frame P
    (origin at the E7-E10 centroid, z the facet's outward normal), the frame the controllers servo.
  -->
  <joint name="hand_mount" type="fixed">
    <parent link="wam_tool_plate"/>
    <child link="hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="2.95158155489e-05 -0.0139493184010568 0.0531445537128028" rpy="0 0 0"/>
      <mass value="1.12524812146881"/>
      <inertia ixx="0.0021178821290723" ixy="-6.161774594e-07" ixz="1.379837818e-06" iyy="0.0011814592421113" iyz="0.0003144115967774" izz="0.0018503215672374"/>
    </inertial>
  </link>
  <joint name="finger_inner_joint" type="fixed">
    <parent link="hand"/>
    <child link="finger_inner"/>
    <origin xyz="0 0.05 0.076" rpy="1.570796326794897 0 1.570796326794897"/>
  </joint>
  <link name="finger_inner">
    <inertial>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <mass value="0.045472641717701"/>
      <inertia ixx="2.2736320859e-06" ixy="0" ixz="0" iyy="1.9704811411e-05" iyz="0" izz="1.9704811411e-05"/>
    </inertial>
  </link>
  <joint name="finger_distal_joint" type="fixed">
    <parent link="finger_inner"/>
    <child link="finger_distal"/>
    <origin xyz="0.07 0 0" rpy="0 0 0.733038285837618"/>
  </joint>
  <link name="finger_distal">
    <inertial>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <mass value="0.0302792368134878"/>
      <inertia ixx="1.5139618407e-06" ixy="0" ixz="0" iyy="7.0651552565e-06" iyz="0" izz="7.0651552565e-06"/>
    </inertial>
  </link>
  <joint name="finger_tip_frame" type="fixed">
    <parent link="finger_distal"/>
    <child link="finger_tip"/>
    <origin xyz="0.05 0.0095 0" rpy="-1.570796326794897 0 0"/>
  </joint>
  <link name="finger_tip"/>
  <joint name="biotac_mount" type="fixed">
    <parent link="finger_distal"/>
    <child link="biotac"/>
    <origin xyz="0.07 0 0" rpy="1.570796326794897 0 0"/>
  </joint>
  <link name="biotac">
    <inertial>
      <origin xyz="-0.00732 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="6.69336e-07" ixy="0" ixz="0" iyy="2.294668e-06" iyz="0" izz="2.294668e-06"/>
    </inertial>
  </link>
  <joint name="facet_frame" type="fixed">
    <parent link="biotac"/>
    <child link="facet"/>
    <origin xyz="0.003031 0 -0.00333" rpy="2.617993877991494 0 1.570796326794897"/>
  </joint>
  <link name="facet"/>
</robot>
