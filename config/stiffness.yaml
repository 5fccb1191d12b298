# Parameter study over the leg stiffness k at the paper's energy, 820 J: k = 12, 15 (paper
# Table I) and 18 kN/m, at a coarse resolution (3,000 mesh vertices, 100 angles of attack;
# about 5-10 minutes on 2 cores with the book).
#   snakemake -j2 --configfile config/stiffness.yaml
# Overrides config/config.yaml (loaded first). A parameter set at params keeps its E820/
# folder; the others are named by the parameter that differs (E820_k12000/, E820_k18000/).
# The study joins them in k_study.nc with figures/k_study.png and figures/k_study_angles.png,
# all in results/stiffness/ (its own folder: the resolution differs from the default run's),
# and the book's parameter-study chapter shows it.
energies: [820]
book_energy: 820
# one or two of k, m, r0, g with their values; the energy axis is `energies`
study:
  k: [12000.0, 15000.0, 18000.0]   # leg stiffness [N/m]
mesh:
  n_vertices: 3000
alpha:
  min: 55.0
  max: 90.0
  count: 100
sweep:
  chunks: 4
variants:
  n_vertices: 1000
  alpha_count: 50
results_dir: results/stiffness
