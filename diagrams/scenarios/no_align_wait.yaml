# The paper's press without the wait for the facet to align (align_imbalance 0): F_des ramps at 4 N/s from contact
# to the target whatever the electrode pairs say, from palpate experiment's pose. Without the wait the time to the
# target is the ramp's alone and no longer orders the materials by hardness, and from steep tilts a hard surface's
# press can be lost: the facet's edge touches first, reads low, and the force loop presses it on. See
# docs/scenario.md (align_imbalance, align_max_wait_s).
material: polyurethane_30a
tilt_deg: [6, -4]
offset_mm: [3, -2]
align_imbalance: 0
