# The viewer test's press: short (4 N on the softest sample, a 0.6 s hold, the surface 2 mm under the nominal pose,
# a 400-patch skin) but with everything the page draws: the reach, the approach, the press, the hold, a tilted
# surface the fingertip sinks into.
material: polyurethane_30oo
object: slab
tilt_deg: [6, -4]
offset_mm: [3, -2]
surface_gap_mm: 2
target_force_N: 4
hold_s: 0.6
patches: 400
