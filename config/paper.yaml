# The paper's resolution: 65896 mesh vertices (131245 triangles, 545 on the boundary)
# and 400 angles of attack in [55, 90] degrees, at E = 820 J.
#   snakemake -j2 --configfile config/paper.yaml
# Overrides config/config.yaml (loaded first); results go to their own folder so the
# default-resolution results stay valid.
energies: [820]
mesh:
  n_vertices: 65896
alpha:
  min: 55.0
  max: 90.0
  count: 400
sweep:
  # 50 angles per job: each job shares a point's first stance between its angles, so fewer,
  # wider chunks do less work (measured: 5.4 us of CPU per map with 50 angles per job,
  # 7.7 us with 10)
  chunks: 8
results_dir: results/paper
