"""Weighted nonlinear least squares with noise from the residuals, the Gauss-Newton covariance and
identifiability from the singular values of the scaled Jacobian (docs/calibration.md C6-C10).

The problem is given as a callable ``theta -> (prediction, J)`` (numpy; J the exact Jacobian from
CasADi), the measured values and a channel index per value. theta is scaled (1 = the start).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

#: A direction whose 1-sigma exceeds this (relative to the start values) is not identified (C10).
UNIDENTIFIED_SIGMA = 1.0
#: Or whose singular value is below this fraction of the largest (numerically null).
NULL_FRACTION = 1e-8
#: A parameter with a component above this along a non-identified direction gets no sigma.
COMPONENT_TOLERANCE = 1e-3
#: Noise re-estimation rounds (C8), at most; fewer once sigma-hat changes by less than NOISE_SETTLED.
ROUNDS = 4
NOISE_SETTLED = 0.01
MAX_ITERATIONS = 60
TOLERANCE = 1e-10

Model = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class Fit:
    """The solution of (C6) with its statistics (all in scaled parameters theta)."""

    theta: np.ndarray
    covariance: np.ndarray
    identified: np.ndarray  # bool per parameter: it has a sigma
    singular_values: np.ndarray  # of the weighted, scaled Jacobian at the solution
    directions: np.ndarray  # right singular vectors, columns, in the order of singular_values
    null_directions: np.ndarray  # columns: the directions that are not identified (C10)
    noise: np.ndarray  # sigma-hat per channel (C8)
    prediction: np.ndarray
    converged: bool
    iterations: int
    at_bound: np.ndarray  # bool per parameter


def weighted(prediction, J, theta, measured, sigma_of_value, prior) -> tuple[np.ndarray, np.ndarray]:
    """Weighted residuals r and their Jacobian (C6; the prior rows appended)."""
    r = (prediction - measured) / sigma_of_value
    Jw = J / sigma_of_value[:, None]
    if prior is not None:
        mean, sigma = prior
        rows = np.isfinite(sigma)
        r = np.concatenate([r, (theta[rows] - mean[rows]) / sigma[rows]])
        Jw = np.vstack([Jw, np.eye(len(theta))[rows] / sigma[rows, None]])
    return r, Jw


def _identified_subspace(Jw: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    p = Jw.shape[1]
    if Jw.shape[0] < p:  # fewer values than parameters: the missing singular values are 0
        Jw = np.vstack([Jw, np.zeros((p - Jw.shape[0], p))])
    R = np.linalg.qr(Jw, mode="r")  # p x p, the same singular values and right vectors as Jw
    _, s, Vt = np.linalg.svd(R)
    keep = (s >= UNIDENTIFIED_SIGMA**-1) & (s >= NULL_FRACTION * max(s[0], 1e-300))
    return s, Vt.T, keep


def _leverage(Jw: np.ndarray) -> np.ndarray:
    """Diagonal of the hat matrix J (J'J)^+ J' over the identified directions: the degrees of freedom
    each value gives to the fit (they sum to the number of identified directions, C8)."""
    s, V, keep = _identified_subspace(Jw)
    U = Jw @ V[:, keep] / s[keep]
    return np.sum(U**2, axis=1)


def levenberg_marquardt(model: Model, theta0, measured, sigma_of_value, lower, upper, prior=None):
    """Minimise |r|^2 over the identified directions within the bounds (C7).

    Returns (theta, converged, iterations, prediction, J) at the solution.
    """
    theta = np.clip(np.array(theta0, dtype=float), lower, upper)
    prediction, J = model(theta)
    r, Jw = weighted(prediction, J, theta, measured, sigma_of_value, prior)
    cost, mu = r @ r, 1e-3
    for iteration in range(1, MAX_ITERATIONS + 1):
        _, V, keep = _identified_subspace(Jw)
        basis = V[:, keep]  # steps only along what the data determine
        if basis.shape[1] == 0:
            return theta, True, iteration, prediction, J
        Jr = Jw @ basis
        H, g = Jr.T @ Jr, Jr.T @ r
        while True:
            z = np.linalg.solve(H + mu * np.diag(np.diag(H)) + 1e-300 * np.eye(len(g)), -g)
            trial = np.clip(theta + basis @ z, lower, upper)
            trial_prediction, trial_J = model(trial)
            r_new, J_new = weighted(trial_prediction, trial_J, trial, measured, sigma_of_value, prior)
            new_cost = r_new @ r_new
            if np.isfinite(new_cost) and new_cost <= cost:
                break
            mu *= 10
            if mu > 1e12:
                return theta, False, iteration, prediction, J
        step = np.abs(trial - theta).max()
        decrease = (cost - new_cost) / max(cost, 1e-300)
        theta, r, Jw, cost, mu = trial, r_new, J_new, new_cost, max(mu / 10, 1e-12)
        prediction, J = trial_prediction, trial_J
        if step < TOLERANCE or decrease < TOLERANCE:
            return theta, True, iteration, prediction, J
    return theta, False, MAX_ITERATIONS, prediction, J


def fit(model: Model, theta0, measured, channel_of_value, lower, upper, prior=None) -> Fit:
    """Solve (C6) with the channel noise estimated from the residuals (C8); covariance (C9), identifiability (C10).

    Parameters
    ----------
    model
        theta -> (prediction, dprediction/dtheta), numpy.
    theta0, lower, upper
        Scaled start and bounds.
    measured
        The measured values, stacked as the prediction.
    channel_of_value
        Channel index (0..c-1) of every measured value.
    prior
        (mean, sigma) arrays in scaled units, sigma = inf where no prior is stated; or None.
    """
    measured = np.asarray(measured, dtype=float)
    channel = np.asarray(channel_of_value)
    channels = int(channel.max()) + 1
    counts = np.bincount(channel, minlength=channels)
    spans = np.array(
        [np.ptp(measured[channel == c]) or np.abs(measured[channel == c]).max() or 1.0 for c in range(channels)]
    )
    noise = 0.01 * spans
    theta, converged, iterations = np.array(theta0, dtype=float), False, 0
    for _ in range(ROUNDS):
        theta, converged, its, prediction, J = levenberg_marquardt(
            model, theta, measured, noise[channel], lower, upper, prior
        )
        iterations += its
        rss = np.bincount(channel, weights=(prediction - measured) ** 2, minlength=channels)
        leverage = _leverage(weighted(prediction, J, theta, measured, noise[channel], None)[1])
        dof = np.maximum(counts - np.bincount(channel, weights=leverage, minlength=channels), 1.0)
        previous, noise = noise, np.maximum(np.sqrt(rss / dof), 1e-12 * spans)
        if np.all(np.abs(noise / previous - 1) < NOISE_SETTLED):
            break
    _, Jw = weighted(prediction, J, theta, measured, noise[channel], prior)
    s, V, keep = _identified_subspace(Jw)
    inverse = np.where(keep, 1 / np.where(keep, s, 1.0) ** 2, 0.0)
    covariance = (V * inverse) @ V.T
    null = V[:, ~keep]
    identified = np.linalg.norm(null, axis=1) <= COMPONENT_TOLERANCE if null.size else np.ones(len(theta), bool)
    at_bound = np.isclose(theta, lower, rtol=1e-9, atol=1e-12) | np.isclose(theta, upper, rtol=1e-9, atol=1e-12)
    return Fit(theta, covariance, identified, s, V, null, noise, prediction, converged, iterations, at_bound)
