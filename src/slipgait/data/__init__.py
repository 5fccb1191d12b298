"""Data layer: what the analyses' results are called, say and record, and where they are written.

:mod:`~slipgait.data.attrs`
    The one registry of CF attributes of every variable (applied on every write).
:mod:`~slipgait.data.provenance`
    The one provenance writer and reader (parameters, tolerances, version, commit, time).
:mod:`~slipgait.data.datasets`
    The maps dataset: angle grid, chunks, sweep, merge.
:mod:`~slipgait.data.io`
    Atomic writes of netCDF, JSON (NaN as ``null``) and figures; verified reads.
:mod:`~slipgait.data.integrity`
    The checksum file beside every written file, and the checks of a file, a dataset's
    dims and variables, and a whole results folder.
:mod:`~slipgait.data.paths`
    The layout of the results folder, imported by the Snakemake rules too.
"""
