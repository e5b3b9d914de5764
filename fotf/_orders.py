"""Snapping of orders to the short decimals the user wrote (private; no fotf imports)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

#: orders within ``ORDER_SNAP_TOL * max(1, |o|)`` of a 10-decimal number are snapped to it
ORDER_SNAP_TOL = 1e-12


def _snap_orders(orders: NDArray[np.float64]) -> NDArray[np.float64]:
    """Snap orders carrying round-off from arithmetic to the nearest short decimal.

    ``0.8 + 0.1`` is ``0.9000000000000001`` in floating point; an order within
    ``1e-12 * max(1, |o|)`` of a number with at most 10 decimals is replaced by it,
    so results of arithmetic display, compare and rationalise as the orders the
    user wrote. Orders such as ``1/3`` are more than ``1e-12`` from any 10-decimal
    number and are left alone.
    """
    if orders.size == 0:
        return orders
    with np.errstate(over="ignore", invalid="ignore"):
        short = np.round(orders, 10)
    snap = (np.abs(orders) < 1e5) & (
        np.abs(orders - short) <= ORDER_SNAP_TOL * np.maximum(1.0, np.abs(orders))
    )
    return np.where(snap, short, orders) + 0.0  # + 0.0 turns -0.0 into 0.0
