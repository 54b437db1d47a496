"""Rigid and flexible (FFR) bodies."""
