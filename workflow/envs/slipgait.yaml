# Software of every rule, for `snakemake --sdm conda`, the book included. The run-time
# dependencies of the slipgait package (pyproject.toml, with the same lower bounds: a test
# holds the two lists equal), plus what a rule runs outside Python: npm (nodejs), which
# installs the book's offline MathJax, and git, which names the commit in every file's
# provenance. The package itself is installed from this checkout by slipgait.post-deploy.sh.
# Without --sdm conda, rules run in the Python environment that runs snakemake (the
# project's .venv), which already has all of it.
channels:
  - conda-forge
  - bioconda
  - nodefaults
dependencies:
  # the scripts of the rules load Snakemake's own modules (script: directive) from the
  # snakemake that runs them; the same Python minor version keeps those importable
  - python=3.11
  - numpy>=1.26
  - scipy>=1.11
  - numba>=0.59
  - xarray>=2023.1
  - netcdf4>=1.6
  - matplotlib>=3.7
  - snakemake-minimal>=8
  - jupyter-book>=1.0.4,<2
  - jupytext>=1.16
  - ipykernel>=6
  - pillow>=10
  - pyyaml>=6
  - tqdm>=4.66
  - nodejs>=18
  - git
  - pip
  - setuptools>=68
  - wheel
