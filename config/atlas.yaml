# The atlas of self-stable gaits (slipgait.analyses.atlas): the symmetric fixed points of
# R, W and GR, their spectral radius and the self-stable angle ranges
#   - over (alpha, k) at E = 816 J, the walking energy of Geyer et al. (2006), and
#   - over (alpha, E) at k = 15 kN/m (paper Table I), from just above the lowest energy with
#     a disk (764.3 J at these parameters) to 1800 J, where running is self-stable, in
#     steps of 5 J (the walking band, 770-840 J, is narrow).
#   snakemake -j2 --configfile config/atlas.yaml
# Overrides config/config.yaml (loaded first) by adding this section: the run builds
# results_dir/atlas.nc and figures/atlas.png next to the default results (a few minutes
# on 2 cores), and the book's atlas chapter shows them.
atlas:
  # angles of attack of every row: numpy.linspace(min, max, count) [degree]
  alpha:
    min: 50.0
    max: 90.0
    count: 81
  # the (alpha, k) plane: energy [J] and leg stiffnesses [N/m] (linspace)
  k_plane:
    energy: 816.0
    k:
      min: 10000.0
      max: 40000.0
      count: 31
  # the (alpha, E) plane: leg stiffness [N/m] and energies [J] (linspace)
  energy_plane:
    k: 15000.0
    energy:
      min: 770.0
      max: 1800.0
      count: 207
  # points of the diameter vy = 0 scanned for fixed points at every angle
  n_grid: 401
  threads: 2
