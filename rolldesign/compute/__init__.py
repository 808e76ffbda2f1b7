"""Compiled computation, independent of the model: a CasADi graph replayed over numpy arrays
(`vectorize`), the same graph as generated C (`simd_source`) built into a cached library (`native`),
Functions stored between processes (`store`), and one-car calls through a Function's buffer
(`fast_call`). docs/architecture.md has the map.
"""
