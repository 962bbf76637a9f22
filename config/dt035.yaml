# A numerical-convergence repeat of the paper-scale calibration (issue 6): the same
# experiment as config/config.yaml (loaded first by the Snakefile) with dt: auto taking
# 0.35 instead of 0.5 of the bond network's stability limit, where the peak force of the
# stiffest screening corners has converged (docs/puncture.md). Run it in a second clone,
# so that its results/ do not replace the first run's:
#   make reproduce CONFIG=config/dt035.yaml
puncture:
  dt_bond_fraction: 0.35
