"""Figures. The only layer that imports matplotlib (python-control's rule)."""
