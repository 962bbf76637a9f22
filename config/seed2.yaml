# The robustness repeat of the paper-scale calibration (issue 6): the same experiment as
# config/config.yaml (loaded first by the Snakefile) on specimens of another seed. Run it
# in a second clone, so that its results/ do not replace the first run's:
#   make reproduce CONFIG=config/seed2.yaml
seed: 20240617
report:
  compare_with: reports/results   # its sibling: the seed-1 run of config/config.yaml
