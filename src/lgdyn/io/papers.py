"""The source papers, as user-facing text names them: by author and year.

The files in ``shared/seeds`` are numbered, and the code's docstrings cite
them so ("seed 001 eq 9").  Text a user reads (help, output, errors, the
nomenclature) names the paper instead: :func:`cite` rewrites the numbers.
The tire-dynamics paper names no author in its text, so it is named by its
title; Sperling's comparison of shimmy theories gives no year (its latest
reference is from 1985).
"""

from __future__ import annotations

import re

#: Seed 000 (a conference paper whose text names no author).
TIRE_DYNAMICS = "'Application of tire dynamics to aircraft landing gear design analysis'"
#: Seed 001: Journal of Vibroengineering 16(1), 2014, article 1147.
FENG_2014 = "Feng et al. (2014)"
#: Seed 002: Journal of Vibration and Control, 1999.
ESMAILZADEH_1999 = "Esmailzadeh and Farzaneh (1999)"
#: Seed 003 (TU Munich).
SPERLING = "Sperling's comparison of shimmy theories"
#: Seed 004: Aerospace Science and Technology 12, 2008.
GUALDI_2008 = "Gualdi et al. (2008)"
#: The nose gear of the demo and examples.
SOMIESKI_1997 = "Somieski (1997)"

_BY_SEED = {"000": TIRE_DYNAMICS, "001": FENG_2014, "002": ESMAILZADEH_1999,
            "003": "Sperling", "004": GUALDI_2008}
_SEED = re.compile(r"\b[Ss]eed (00[0-4])\b")


def cite(text: str) -> str:
    """``text`` with each "seed 00N" replaced by the paper's authors and year."""
    return _SEED.sub(lambda match: _BY_SEED[match.group(1)], text)
