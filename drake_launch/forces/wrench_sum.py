"""`sum_rows`: wrench rows summed per body, in row order.

The force host (`diagram/hull_forces.py`) stacks every effect's rows [m_Bo; f] (moment
about each body's origin Bo, both in W) and adds them per body with this kernel, in the
order of the effects: the order in which the plant would add the forces of a list, so the
sums are bit for bit those of the forces applied one by one.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def sum_rows(rows, slot, nb):
    """(nb, 6) W[j] = Σ rows[r] over slot[r] = j, added in row order from zero: the order
    in which the plant adds the forces of a list, so that the sum is bit for bit the one a
    multiplexer of the systems' lists would give the plant."""
    W = np.zeros((nb, 6))
    for r in range(rows.shape[0]):
        for c in range(6):
            W[slot[r], c] += rows[r, c]
    return W
