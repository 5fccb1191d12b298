"""Figures: one style for every plot of the package."""
