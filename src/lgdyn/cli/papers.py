"""The source papers, as user-facing text names them: by author and year.

The files in ``shared/seeds`` are numbered; the command line and its output
never say "seed 001" but name the paper.  The tire-dynamics paper names no
author in its text, so it is named by its title; Sperling's comparison of
shimmy theories gives no year (its latest reference is from 1985).
"""

#: Seed 000.
TIRE_DYNAMICS = "'Application of tire dynamics to aircraft landing gear design analysis'"
#: Seed 001: Journal of Vibroengineering 16(1), 2014, article 1147.
FENG_2014 = "Feng, Nie, Zhang and Peng (2014)"
#: Seed 002.
ESMAILZADEH_1999 = "Esmailzadeh and Farzaneh (1999)"
#: Seed 003.
SPERLING = "Sperling's comparison of shimmy theories (TU Munich)"
#: The nose gear of the demo and examples.
SOMIESKI_1997 = "Somieski (1997)"
