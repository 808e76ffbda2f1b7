"""Proxy watch: where a study reads the equivalent 2-DOF model's yaw mode, what the exact 3-DOF model did.

`natural_frequency` and `damping_ratio` are omega_n', zeta' of the equivalent 2-DOF model (theory section
7): roll is assumed to follow the lateral acceleration statically. With large roll-steer rates and a roll
mode close to the yaw mode that is false, and an optimiser can move zeta' one way while the car (the
3-DOF model of section 8) moves the other. For every speed at which a study targets or constrains one of
them, `proxy_watch` evaluates the exact counterparts (`yaw_natural_frequency`, `yaw_damping_ratio`,
`yaw_rate_overshoot`) before and after and writes one warning line where the exact model moves the other
way or differs from the proxy by more than `RELATIVE_THRESHOLD`.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import asdict, dataclass

from ..errors import RolldesignError
from ..model.registry import metric_info
from ..params import Design, Vehicle
from ..report import display_value, json_safe
from .encoding import reads
from .reevaluation import DEFAULT_SPEED, OnFirstRead, evaluated
from .study import Study

#: The equivalent 2-DOF metrics and their exact 3-DOF counterparts.
PROXIES = {"natural_frequency": "yaw_natural_frequency", "damping_ratio": "yaw_damping_ratio"}
#: What the watch shows: the proxies and the exact model's yaw mode and step overshoot.
SHOWN = ("natural_frequency", "damping_ratio", "yaw_natural_frequency", "yaw_damping_ratio", "yaw_rate_overshoot")
#: Relative difference |exact / proxy - 1| of the answer above which the watch warns.
RELATIVE_THRESHOLD = 0.10


@dataclass(frozen=True)
class ProxyWatch:
    """The proxies and their exact counterparts at one speed [m/s], before and after (SI), and the warning."""

    speed: float
    before: dict[str, float]
    after: dict[str, float]
    warning: str

    def to_dict(self) -> dict:
        return {**asdict(self), "before": json_safe(self.before), "after": json_safe(self.after)}


def _values(vehicle: Vehicle, design: Design, speed: float) -> dict[str, float]:
    try:
        values = evaluated(vehicle, design, speed, 0.0)
    except RolldesignError:
        return {name: math.nan for name in SHOWN}
    return {name: values.get(name, math.nan) for name in SHOWN}


def _shown(name: str, value: float) -> str:
    """A value in its display unit, with the unit ("1.29 Hz", "0.518", "20.3 %")."""
    info = metric_info(name)
    unit = f" {info.display}" if info.display else ""
    return f"{display_value(value, info.unit, info.display):.3g}{unit}"


def _moved(before: float, after: float) -> float:
    return after - before if math.isfinite(before) and math.isfinite(after) else 0.0


def warning(before: dict[str, float], after: dict[str, float], proxies: list[str]) -> str:
    """One line: where the exact model moves against the proxy or differs from it by > `RELATIVE_THRESHOLD`."""
    reasons = []
    for proxy in proxies:
        exact = PROXIES[proxy]
        d_proxy, d_exact = _moved(before[proxy], after[proxy]), _moved(before[exact], after[exact])
        if d_proxy * d_exact < 0:
            reasons.append(
                f"{proxy} {_shown(proxy, before[proxy])} -> {_shown(proxy, after[proxy])} but the exact {exact} "
                f"{_shown(exact, before[exact])} -> {_shown(exact, after[exact])} (the other way)"
            )
        elif math.isfinite(after[proxy]) and after[proxy] != 0 and math.isfinite(after[exact]):
            gap = after[exact] / after[proxy] - 1
            if abs(gap) > RELATIVE_THRESHOLD:
                reasons.append(
                    f"the exact {exact} {_shown(exact, after[exact])} differs from {proxy} "
                    f"{_shown(proxy, after[proxy])} by "
                    f"{100 * gap:+.0f} % (> {100 * RELATIVE_THRESHOLD:.0f} %)"
                )
    if "damping_ratio" in proxies:
        d_zeta, d_overshoot = (_moved(before[n], after[n]) for n in ("damping_ratio", "yaw_rate_overshoot"))
        if d_zeta > 0 and d_overshoot > 1e-4:
            reasons.append(
                f"yaw_rate_overshoot rises {_shown('yaw_rate_overshoot', before['yaw_rate_overshoot'])} -> "
                f"{_shown('yaw_rate_overshoot', after['yaw_rate_overshoot'])} although damping_ratio rises"
            )
    if not reasons:
        return ""
    return "the equivalent 2-DOF proxy misleads: " + "; ".join(reasons) + " (target the exact 3-DOF metrics)"


class LazyProxyWatch(OnFirstRead, Sequence):
    """The watches of `proxy_watch`, evaluated on first read (the exact 3-DOF model before and after costs
    more than a solve); equal to the tuple of its watches."""

    def __init__(self, study: Study, vehicle: Vehicle, design: Design, speeds: dict[float, list[str]]):
        self._args = (study, vehicle, design, speeds)

    def _compute(self) -> tuple[ProxyWatch, ...]:
        return _watches(*self._args)

    def __getitem__(self, index):
        return self._all()[index]

    def __len__(self) -> int:
        return len(self._args[3])

    def __iter__(self) -> Iterator[ProxyWatch]:
        return iter(self._all())

    def __eq__(self, other: object) -> bool:
        return tuple(self) == (tuple(other) if isinstance(other, Sequence) else other)

    __hash__ = None  # (a cache inside)


def proxy_watch(study: Study, vehicle: Vehicle, design: Design) -> Sequence[ProxyWatch]:
    """A `ProxyWatch` per speed at which the study reads `natural_frequency` or `damping_ratio` (evaluated
    on first read: `LazyProxyWatch`; ``()`` when the study reads neither)."""
    speeds: dict[float, list[str]] = {}
    for metric, point, _case in reads(study):  # the base car's speeds (the exact model per case: not yet)
        if metric in PROXIES:
            speed = point.speed if point.speed is not None else DEFAULT_SPEED
            speeds.setdefault(speed, [])
            if metric not in speeds[speed]:
                speeds[speed].append(metric)
    return LazyProxyWatch(study, vehicle, design, speeds) if speeds else ()


def _watches(study: Study, vehicle: Vehicle, design: Design, speeds: dict[float, list[str]]) -> tuple:
    watches = []
    for speed, proxies in speeds.items():
        before = _values(study.vehicle, study.design, speed)
        after = _values(vehicle, design, speed)
        watches.append(ProxyWatch(speed, before, after, warning(before, after, proxies)))
    return tuple(watches)
