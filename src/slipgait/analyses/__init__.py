"""Analyses built on the one-step maps: regions, fixed points, planner, claims."""
