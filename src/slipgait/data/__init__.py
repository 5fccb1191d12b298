"""Data layer: CF attributes, provenance, datasets, atomic I/O and result paths."""
