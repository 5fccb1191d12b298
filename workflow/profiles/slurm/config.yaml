# Workflow profile for a Slurm cluster (Snakemake >= 8 with the Slurm executor plugin):
#
#   .venv/bin/pip install snakemake-executor-plugin-slurm
#   .venv/bin/snakemake --workflow-profile workflow/profiles/slurm --configfile config/paper.yaml
#
# Every job is submitted with sbatch; the rules' own `threads`, `resources: mem_mb`
# (memory [MB]) and `resources: runtime` (walltime [min]) size each job, so the sweep
# chunks run as independent cluster jobs side by side. Account and partition are
# cluster-specific: give them on the command line,
#   --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION
# (the plugin guesses the account if it is not given). The repository and its .venv
# must be on a file system that the compute nodes see.
executor: slurm
jobs: 200                 # jobs queued or running at once
latency-wait: 60          # seconds to wait for outputs to appear on the shared file system
retries: 1                # a failed job is resubmitted once, with memory and runtime doubled
rerun-incomplete: true    # a job killed half-way is rerun, never taken as done
show-failed-logs: true
set-threads:
  sweep_chunk: 4          # numba threads per sweep job
  regions: 8
