"""Geometric parameters of the aerial manipulator.

The paper (Andaluz et al.) gives no numbers for the link lengths, so the defaults
of :class:`UAMParams` are our choice: plausible values for a 3-DOF arm carried by
a small (about 0.5 m rotor-to-rotor) quadrotor. They only scale the arm part of
the Jacobian; the quadrotor block of ``J`` does not depend on them.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import NDArray

__all__ = ["UAMParams"]


@dataclass(frozen=True)
class UAMParams:
    """Link lengths of the quadrotor-mounted 3-DOF arm, in metres.

    Parameters
    ----------
    l1 : float, default 0.05
        Length of link 1, the link that turns about the vertical yaw axis
        (joint ``theta1``). Must be positive.
    l2 : float, default 0.20
        Length of link 2 (upper arm, joint ``theta2``). Must be positive.
    l3 : float, default 0.15
        Length of link 3 (forearm up to the end effector, joint ``theta3``).
        Must be positive.
    lc : float, default 0.05
        Vertical offset ``l_c`` added to the end-effector height in §2.3 of the
        paper, ``z_ee = z_E + z_e + l_c`` (distance between the quadrotor
        reference point and its centre of mass). Must be non-negative: zero
        means the arm base sits at the quadrotor reference point.

    Notes
    -----
    The paper does not give lengths; these defaults are ours (see
    :doc:`/paper_departures`). The dataclass is frozen, hence hashable, so a
    model and its compiled kernels can be cached per parameter set.

    Examples
    --------
    >>> from uam import UAMParams
    >>> p = UAMParams()
    >>> p.l2, p.l3
    (0.2, 0.15)
    >>> UAMParams(l2=0.3).reach
    0.45
    >>> UAMParams(l1=-1.0)
    Traceback (most recent call last):
    ...
    ValueError: l1 must be a positive finite length in metres, got -1.0
    """

    l1: float = 0.05
    l2: float = 0.20
    l3: float = 0.15
    lc: float = 0.05

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise TypeError(
                    f"{f.name} must be a real number (metres), got {type(value).__name__} "
                    f"{value!r}"
                )
            value = float(value)
            if f.name == "lc":
                if not (math.isfinite(value) and value >= 0.0):
                    raise ValueError(
                        f"lc must be a non-negative finite length in metres, got {value!r}"
                    )
            elif not (math.isfinite(value) and value > 0.0):
                raise ValueError(
                    f"{f.name} must be a positive finite length in metres, got {value!r}"
                )
            object.__setattr__(self, f.name, value)

    @property
    def reach(self) -> float:
        """Reach of the arm in its vertical plane, ``l2 + l3``.

        Returns
        -------
        float
            Distance from the shoulder (joint 2) to the end effector with the
            arm stretched.

        Examples
        --------
        >>> from uam import UAMParams
        >>> UAMParams(l2=0.2, l3=0.1).reach
        0.30000000000000004
        """
        return self.l2 + self.l3

    def as_array(self) -> NDArray[np.float64]:
        """Return ``[l1, l2, l3, lc]`` as a float array.

        Returns
        -------
        numpy.ndarray
            Shape ``(4,)``; the argument order of the generated kernels.

        Examples
        --------
        >>> from uam import UAMParams
        >>> UAMParams().as_array()
        array([0.05, 0.2 , 0.15, 0.05])
        """
        return np.array([self.l1, self.l2, self.l3, self.lc])
