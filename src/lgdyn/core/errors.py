"""The one error type for bad parameters and impossible requests."""

from __future__ import annotations


class ParameterError(ValueError):
    """A parameter, key or range that lgdyn cannot accept.

    Parameters
    ----------
    key
        Dotted path of the offending item, such as ``gear.mass``.
    problem
        What is wrong and, where possible, how to fix it.
    """

    def __init__(self, key: str, problem: str) -> None:
        super().__init__(f"{key}: {problem}")
        self.key = key
        self.problem = problem

    def within(self, prefix: str) -> ParameterError:
        """Return the same error with ``prefix.`` put before its key."""
        return type(self)(f"{prefix}.{self.key}" if self.key else prefix, self.problem)


class SpuriousRootWarning(UserWarning):
    """A truncated delay series produced roots that the exact model does not have."""
