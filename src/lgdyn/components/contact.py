"""The contact interface: what a structure tells a wheel's tire, and what the tire returns.

One port per wheel.  The structure drives the **kinematics of the wheel
hub** in ground axes (x forward along the runway, y left, z up; see
``docs/conventions.md``): its position, velocity, yaw (heading) and camber.
A wheel block may drive the hub's ``spin_rate``.  The tire drives the
**loads on the hub** in the wheel's heading axes (x along the heading in
the ground plane, y to its left in the ground plane, z up): the ground's
force on the tire and the moment about the hub.  A lateral shimmy tire
reads the lateral and yaw subset and drives ``fy`` and ``mz``; a braking
tire reads the rest.  The structure applies the loads by virtual work
(:mod:`lgdyn.components.mechanics`).

For a wheel without camber the contact centre lies straight below the hub,
so the hub's ``x`` and ``y`` are the contact centre's: the ``y_c`` of the
shimmy literature.
"""

from __future__ import annotations

from lgdyn.core.signals import Signal

#: The hub kinematics a structure drives at each port, by local name.
KINEMATICS = (
    Signal("x", "m", "hub position, forward (ground axes; the distance run plus the offset)"),
    Signal("y", "m", "hub position, lateral, positive left (the contact centre's y_c)"),
    Signal("z", "m", "hub height above the undeflected ground plane"),
    Signal("vx", "m/s", "hub velocity, forward (ground axes)"),
    Signal("vy", "m/s", "hub velocity, lateral, positive left (ground axes)"),
    Signal("vz", "m/s", "hub velocity, up (ground axes)"),
    Signal("yaw", "rad", "heading of the wheel plane, positive nose-left"),
    Signal("yaw_rate", "rad/s", "rate of the heading"),
    Signal("camber", "rad", "tilt of the wheel plane about its heading, positive top-left"),
    Signal("camber_rate", "rad/s", "rate of the camber"),
)
#: The loads a tire drives at each port, heading axes, by local name.
LOADS = (
    Signal("fx", "N", "force on the tire from the ground, along the heading", flow=True),
    Signal("fy", "N", "force on the tire from the ground, lateral, positive left", flow=True),
    Signal("fz", "N", "force on the tire from the ground, up", flow=True),
    Signal("mx", "N*m", "moment on the hub about the heading axis", flow=True),
    Signal("my", "N*m", "moment on the hub about the lateral axis", flow=True),
    Signal("mz", "N*m", "moment on the hub about the vertical axis (aligning moment)",
           flow=True),
)
#: Driven by a wheel block, not the structure.
SPIN_RATE = Signal("spin_rate", "rad/s", "spin of the wheel about its axle, rolling forward")
#: Driven by an axle that carries the wheel off the structure's hub (dual wheels): where the
#: wheel's hub runs in straight running.  A tire whose states are ground positions (a trace
#: laid on the runway) measures them from it, so that straight running is its rest.
ROLLING_LINE = Signal("rolling_line", "m", "lateral position of the wheel's straight rolling "
                                           "line, positive left", default=0.0)


def port_signals(port: str, signals: tuple[Signal, ...]) -> tuple[Signal, ...]:
    """``signals`` renamed into port ``port`` (``contact.vy``)."""
    return tuple(Signal(f"{port}.{s.name}", s.unit, s.description, s.flow, s.default, s.size)
                 for s in signals)


def contact_inputs(port: str, names: tuple[str, ...]) -> tuple[Signal, ...]:
    """The kinematic inputs ``names`` of a tire at ``port``, in that order."""
    known = {s.name: s for s in (*KINEMATICS, SPIN_RATE, ROLLING_LINE)}
    return port_signals(port, tuple(known[n] for n in names))


def contact_loads(port: str, names: tuple[str, ...]) -> tuple[Signal, ...]:
    """The load outputs ``names`` of a tire at ``port``, in that order."""
    known = {s.name: s for s in LOADS}
    return tuple(Signal(f"{port}.{known[n].name}", known[n].unit, known[n].description)
                 for n in names)


#: The forward speed of the aircraft over the runway.
SPEED = Signal("speed", "m/s", "forward speed over the runway")
#: The distance run from the start (zero, the start of the runway, where nothing drives it).
DISTANCE = Signal("distance", "m", "distance run over the runway from the start", default=0.0)
