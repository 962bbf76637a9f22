# The time-step rule of the runs before 2026-12-16 (issue 6): dt: auto = min(0.2 x Rayleigh
# time, 0.5 x the bond network's stability limit), stable but not converged at several
# design points (docs/puncture.md "Time step across the design"). The same experiment as
# config/config.yaml otherwise (loaded first by the Snakefile); its results are in the git
# history (git show 7b712ad:reports/results/...). Run it in a second clone:
#   make reproduce CONFIG=config/dt_previous.yaml
puncture:
  dt_rayleigh_fraction: 0.2
  dt_bond_fraction: 0.5
  max_contact_stability: 0     # the stability monitor did not exist then: off
report:
  compare_with: null   # the published second seed ran on today's rule: not this experiment
