# Parameter study over the total energy at the default resolution.
#   snakemake -j2 --configfile config/energies.yaml
# Overrides config/config.yaml (loaded first). The results share results/ with the
# default run, so E820 is not computed twice.
energies: [780, 800, 820, 840, 860, 880, 900]
book_energy: 820
