"""Module-level functions for the sweep tests (worker processes must import them)."""

import os


def affine(a, b, scale=1.0):
    """A metric pair that depends on both parameters and on their order."""
    return {"s": scale * (a + 10 * b), "d": a - b}


def fails_at_three(a):
    """Raises for a == 3."""
    if a == 3:
        raise ZeroDivisionError("a is three")
    return {"sq": a * a}


def pid_of(a):
    """The worker process that ran the task."""
    return {"pid": os.getpid()}


def unpicklable_result_at_three(a):
    """A result that cannot travel back from a worker process for a == 3."""
    return {"sq": a * a, "extra": (lambda: a) if a == 3 else 0}
