# Overlay: the bonded-model reading closest to the paper's EDEM runs in docs/edem-parity.md
# (the fit set's best setting, `contact_shared`). Not the default: it does not reach every
# target there. Use it on top of an experiment config, e.g.
#   snakemake --workflow-profile workflow/profiles/default \
#     --configfile config/config.yaml config/edem_semantics.yaml -- paper_points
target_force: 4.633            # measured mean maximum puncture force [N] (paper)
puncture:
  bond_lifetime: contact       # a bond ends once its contact spheres separate (EDEM: contacts only)
  bond_network: shared         # one network, formed at formation_contact_radius, for every run
  formation_contact_radius: 1.05e-3   # centre distance 2.1 mm: 5.9 bonds per particle (paper 5.7)
report:
  compare_with: null   # the published seeds ran on plugcal's reading, not this one
