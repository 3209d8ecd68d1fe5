# The paper's press without the wait for the facet to align: F_des ramps at 4 N/s from contact to the target
# whatever the electrode pairs say (exploration_supervisor.h, align_imbalance). palpate experiment's pose.
# Measured 2026-12-18 (palpate press --scenario diagrams/scenarios/no_align_wait.yaml --material M): all five
# reached 10 N in 2.31-2.44 s, the ramp alone, in no order of hardness; aluminium's indentation at 5 N then read
# 8.90 mm, above neoprene's 8.08. From (10, -5) deg aluminium still held (9.97 N, tilt error 0.25 deg), but from
# (20, 0) and (0, -20) its press was lost (the supervisor stopped: estimator saturated at 42.9 N true, lost contact
# at 35.0 N): the facet's edge touches first, reads low, and the force loop presses it on.
material: polyurethane_30a
tilt_deg: [6, -4]
offset_mm: [3, -2]
align_imbalance: 0
