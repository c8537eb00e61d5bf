"""The braking loop's default break, in a module of its own so that the command line can
name it in ``--help`` without importing the loop analysis (and numba) at start-up."""

#: The default break: the controller's filtered force into the brake.
DEFAULT_BREAK = "antiskid.brake_force"
