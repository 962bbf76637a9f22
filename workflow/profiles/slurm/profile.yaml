# SLURM profile for plugcal (snakemake 9.19+, snakemake-executor-plugin-slurm 2.8.x).
#
#   snakemake --workflow-profile workflow/profiles/slurm --configfile config/config.yaml
#
# Run it on the login node, from a directory on a filesystem the compute nodes share (the
# plugin assumes a shared filesystem: jobs read inputs and write outputs in place).
# Account and partition: see the default-resources comments and docs/slurm.md.

# Submit every job with sbatch through the slurm executor plugin.
executor: slurm

# At most this many SLURM jobs queued or running at once (an array counts once per task).
# With the executor plugin, --jobs is the submission limit, not a core count.
jobs: 100

# Upper bound on the CPUs of one submitted job. Must not exceed the CPUs of a node: a wider
# job stays PENDING for ever (reason PartitionConfig) while snakemake waits silently.
# Raise it on clusters with wider nodes; the tests pass --cores 2.
cores: 4

# Shared filesystems (NFS, Lustre, GPFS) show files written on a compute node to the login
# node with a delay; wait this long for outputs before declaring a job failed.
latency-wait: 60

# Defaults for rules that declare nothing. runtime is minutes (sbatch -t), mem_mb is
# per job (sbatch --mem). Rules override them with their own resources:, users with
# --set-resources RULE:KEY=VALUE (which, unlike --default-resources on the command line,
# does not replace this whole list).
default-resources:
  runtime: 60
  mem_mb: 2000
  # Partition: $PLUGCAL_SLURM_PARTITION if set, otherwise empty, and then the plugin
  # submits to the cluster's default partition (the one `sinfo` marks with '*').
  slurm_partition: "__import__('os').environ.get('PLUGCAL_SLURM_PARTITION', '')"
  # Account: $PLUGCAL_SLURM_ACCOUNT if set (checked with sacctmgr/sshare where those
  # work), otherwise empty: the plugin then tries to guess one from sacct and, failing
  # that, submits without -A. The plugin reads no environment variable of its own for it.
  slurm_account: "__import__('os').environ.get('PLUGCAL_SLURM_ACCOUNT', '')"

# Job status by squeue. The plugin (2.8.0) picks `sacct` whenever the sacct binary exists,
# but sacct fails on clusters without an accounting database (slurmdbd), as on the local
# test cluster, and then snakemake silently loses track of its jobs and waits forever.
# squeue needs no database, only that slurmctld keeps finished jobs visible (slurm.conf
# MinJobAge, default 300 s) for longer than the plugin's longest polling interval (180 s):
# a job that vanishes unseen is taken as still running. The plugin itself switches back to
# sacct (if installed) when MinJobAge < 3 x slurm-init-seconds-before-status-checks.
# Clusters with slurmdbd may prefer --slurm-status-command sacct (lighter on slurmctld).
slurm-status-command: squeue

# First status check this many seconds after submission (plugin default 40). The interval
# then grows by 10 s per check without news, up to 180 s.
slurm-init-seconds-before-status-checks: 20

# Job names become plugcal_<run uuid>, so `squeue --me` shows whose jobs these are.
slurm-jobname-prefix: plugcal

# Keep SLURM's own stdout/stderr of successful jobs in .snakemake/slurm_logs/ too (the
# plugin deletes them by default); rule logs go to logs/ regardless.
slurm-keep-successful-logs: true

# The DEM design points of a stage go to SLURM as one job array (one sbatch, one task
# per run, each task with its own CPU and memory) instead of one sbatch per run, so a
# sweep does not flood the scheduler with short jobs. Not job groups: with plugin 2.8.0
# the members of a group job run one at a time inside their allocation (the plugin starts
# the group with `--jobs 1`; snakemake-executor-plugin-slurm issue #469), so a group of 8
# one-thread DEM runs held 4 CPUs and used one (docs/slurm.md).
slurm-array-jobs: dem_puncture

# A job can briefly fail on a node (I/O hiccup, preemption); retry it once.
retries: 1

# Same rerun policy as the default profile.
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
