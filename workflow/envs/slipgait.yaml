# Software of every rule, for `snakemake --sdm conda`. The run-time dependencies of
# the slipgait package (pyproject.toml); the package itself is installed from this
# checkout by slipgait.post-deploy.sh. Without --sdm conda, rules run in the Python
# environment that runs snakemake (the project's .venv), which already has all of it.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - numpy>=1.26
  - scipy>=1.11
  - numba>=0.59
  - xarray>=2023.1
  - netcdf4>=1.6
  - matplotlib>=3.7
  - pyyaml>=6
  - pip
  - setuptools>=68
  - wheel
