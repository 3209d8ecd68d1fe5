# The seed paper's setup (Su et al. 2012): a one-inch slab pressed to 10 N by the facet of the BioTac, the surface
# at a pose the controller is not told. Every field is optional; docs/scenario.md lists all of them.
material: polyurethane_30a     # aluminum | neoprene_50a | polyurethane_30a | polyurethane_50oo | polyurethane_30oo
object: slab                   # slab | sphere:R | cylinder:R | lump:R:D (mm)
thickness_mm: 25.4
tilt_deg: [8, 3]               # about the world's x axis, then about its y axis
offset_mm: [2, 5]
target_force_N: 10
force_rate_N_per_s: 4
hold_s: 2
seed: 1
integrator: arkode-erk3
rtol: 1.0e-3
