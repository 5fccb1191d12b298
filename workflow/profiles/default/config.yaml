# Workflow profile used automatically by every `snakemake` run of this workflow
# (unless another one is chosen with --workflow-profile).
cores: 2                 # the machine's cores; override with -j/--cores
rerun-incomplete: true   # a job killed half-way is rerun, never taken as done
show-failed-logs: true   # print the log file of a failed job
