"""The package version (one place; read by the results file and the command line)."""
__version__ = "0.6.0"
