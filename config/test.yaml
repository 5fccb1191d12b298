# Tiny configuration for the test suite: the whole workflow in seconds.
# Complete on its own (the tests run snakemake in a temporary working directory,
# where config/config.yaml does not exist).
energies: [820]
book_energy: 820
params:
  m: 80.0
  k: 15000.0
  r0: 1.0
  g: 9.81
tolerances:
  rtol: 1.0e-10
  atol: 1.0e-12
  t_max: 5.0
mesh:
  n_vertices: 300
alpha:
  min: 55.0
  max: 90.0
  count: 6
sweep:
  chunks: 3
  threads: 1
regions:
  max_steps: 3
  threads: 1
transition_example:
  n_vertices: 3000
  check_vertices: 2000
  n_initial: 5000
  levels: 3
  pool_initial: 3000
  scan_branches: 30
  beam_width: 24
  field_vertices: 300
variants:
  n_vertices: 200
  alpha_count: 6
  max_steps: 3
  threads: 1
  chains_at_default: true
results_dir: results
