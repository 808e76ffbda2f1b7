"""Named blocks of the NLP parameter vector: the car, bounds, targets and operating points of a study, packed
into the one parameter vector of a built `Problem` (so that new numbers reuse the built solver)."""

from __future__ import annotations

import casadi as ca


class ParameterBlocks:
    """Named blocks of the NLP parameter vector."""

    def __init__(self, sizes: dict[str, int]):
        self.sizes = sizes
        self.symbols = {name: ca.SX.sym(name, size) for name, size in sizes.items()}
        self.vector = ca.vertcat(*self.symbols.values())

    def __getitem__(self, name: str) -> ca.SX:
        return self.symbols[name]

    def block(self, vector, name: str):
        """The entries of block ``name`` in a numeric parameter-sized vector."""
        start = 0
        for key, size in self.sizes.items():
            if key == name:
                return vector[start : start + size]
            start += size
        raise KeyError(name)

    def pack(self, values: dict[str, list[float]]) -> list[float]:
        out: list[float] = []
        for name, size in self.sizes.items():
            block = list(values[name])
            if len(block) != size:
                raise ValueError(f"parameter block {name}: {len(block)} values, expected {size}")
            out.extend(block)
        return out
