"""Command-line interface: ``lgdyn``."""
