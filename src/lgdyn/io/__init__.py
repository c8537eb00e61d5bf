"""The edge: configuration files with units, result files."""

from lgdyn.io.config import Config, load_config, parse_config
from lgdyn.io.files import save_dataset
from lgdyn.io.quantities import parse_option, parse_quantity, parse_range

__all__ = [
    "Config",
    "load_config",
    "parse_config",
    "parse_option",
    "parse_quantity",
    "parse_range",
    "save_dataset",
]
