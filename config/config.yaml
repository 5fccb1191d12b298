# Default configuration: `snakemake -j2` rebuilds everything in minutes on 2 cores,
# at a resolution that still shows the paper's structures. Other configs
# (paper.yaml, energies.yaml) override these keys; see workflow/schemas/config.schema.yaml
# for the meaning and the allowed values of every key.

# total energies [J]: one results_dir/E{energy}/ folder each. The paper's 820 J, and one
# energy either side so that the energy-study chapter has a trend to show
# (config/energies.yaml is the full study; a `study` key adds k, m, r0 or g as an axis,
# e.g. config/stiffness.yaml).
energies: [790, 820, 850]
# the energy the book shows [J] (one of energies)
book_energy: 820

# paper Table I
params:
  m: 80.0        # body mass [kg]
  k: 15000.0     # leg stiffness [N/m]
  r0: 1.0        # rest length of the legs [m]
  g: 9.81        # gravitational acceleration [m/s^2]

# integrator (write floats with a dot: YAML reads 1e-10 as text)
tolerances:
  rtol: 1.0e-10
  atol: 1.0e-12
  t_max: 5.0     # time limit of one chart [s]

mesh:
  n_vertices: 10000  # the paper: 65896

# angles of attack: numpy.linspace(min, max, count) [degree]
alpha:
  min: 55.0
  max: 90.0
  count: 200         # the paper: 400

sweep:
  chunks: 8          # jobs the angle grid is split into
  threads: 1         # threads per sweep job

regions:
  max_steps: 25      # cap of the finite-stability step count (the paper: 25)
  threads: 2

# the claims' variants (rule claim_variants, book energy only): the coarse run swept with the
# tolerances above and with the paper's numerics (Tolerances.paper_numerics())
variants:
  n_vertices: 2000   # mesh of the coarse run
  alpha_count: 100   # angles of the coarse run (alpha min..max above)
  max_steps: 25
  threads: 2
  chains_at_default: false  # the (vertex, angle) chains at the default resolution: minutes

results_dir: results
