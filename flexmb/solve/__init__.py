"""Solvers: time integration."""
