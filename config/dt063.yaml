# A numerical-robustness repeat of the paper-scale calibration (issue 6): the same
# experiment as config/config.yaml (loaded first by the Snakefile) with dt: auto taking
# 0.63 instead of 0.5 of the bond network's stability limit (the largest step studied at
# the paper's optimum in docs/puncture.md). Run it in a second clone, so that its
# results/ do not replace the first run's:
#   make reproduce CONFIG=config/dt063.yaml
puncture:
  dt_bond_fraction: 0.63
