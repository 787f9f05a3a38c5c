"""Straight-line trajectory (workspace scans, study §3.4); see the workspace issue."""
