"""Structures derived with ``sympy.physics.mechanics`` (``tools/derive_structures.py``).

Each module here is generated, committed, and needs no sympy at run time: the
mass matrix, forces and port kinematics of one structure as ``@kernel``
functions of the structure interface (:mod:`lgdyn.components.mechanics`).
``torsion`` and ``swivel`` are the independent derivations that test the
hand-derived Somieski and Sperling blocks; ``brake_strut`` is the source of
:class:`~lgdyn.components.structures.brake_strut.BrakeStrut`.
"""
