"""Payload-picking trajectory (study §5.2); see the payload issue."""
