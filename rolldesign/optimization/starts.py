"""Starting points of a multi-start solve: a Latin hypercube in the scaled variable box [0, 1]^n."""

from __future__ import annotations

import numpy as np

from ..params import whole_number


def latin_hypercube(n_points: int, dims: int, seed: int | None) -> np.ndarray:
    """``n_points`` Latin-hypercube points in [0, 1]^dims, reproducible for a given ``seed``.

    Raises
    ------
    InputError
        A seed that is not None or a whole number >= 0.
    """
    whole_number(seed, "seed", 0, or_none=True)
    rng = np.random.default_rng(seed)
    cells = np.array([rng.permutation(n_points) for _ in range(dims)]).T
    return (cells + rng.random((n_points, dims))) / n_points
