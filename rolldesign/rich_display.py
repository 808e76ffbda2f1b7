"""What a result shows in Jupyter and where the optional notebook packages come from.

`html_table` is the one HTML table every ``_repr_html_`` of rolldesign draws (header, rows of text
cells, a caption, the cells "pass"/"FAIL" and flags that are 0 marked in colour), as pandas and
python-control objects show themselves in a notebook. `optional` imports pandas, xarray or
ipywidgets, and names the extra that installs them (``pip install 'rolldesign[notebook]'``) in one
line when one is missing.
"""

from __future__ import annotations

import html
import math
from collections.abc import Iterable, Sequence
from importlib import import_module
from types import ModuleType

#: The extra of pyproject.toml that installs every optional notebook package.
EXTRA = "notebook"

#: Cell text -> the CSS style of the cell (pass/fail of a requirement, a flag that is false).
_STYLES = {
    "pass": "color:#1a7f37;font-weight:600",
    "FAIL": "color:#cf222e;font-weight:700",
    "no: undefined": "color:#cf222e;font-weight:600",
    "yes: warning": "color:#bc4c00;font-weight:600",
}

#: Flags whose value 0 is no warning (a side of a sign change, or a good state).
QUIET_WHEN_FALSE = frozenset(
    {"understeering", "oversteering", "above_critical_speed", "wheel_lift_front", "wheel_lift_rear"}
)
#: Flags whose value 1 is a warning (the state they name is a bad one).
WARNING_WHEN_TRUE = frozenset({"above_critical_speed", "wheel_lift_front", "wheel_lift_rear"})


class MissingExtraError(ModuleNotFoundError):
    """An optional package (pandas, xarray, ipywidgets) is not installed; the message names the extra."""


def optional(package: str, what: str) -> ModuleType:
    """Import the optional ``package`` that ``what`` needs.

    Raises
    ------
    MissingExtraError
        One line naming ``what``, the package and ``pip install 'rolldesign[notebook]'``.
    """
    try:
        return import_module(package)
    except ImportError:
        raise MissingExtraError(
            f"{what} needs {package}, which is not installed: pip install 'rolldesign[{EXTRA}]'"
        ) from None


def _cell(text: object, tag: str = "td") -> str:
    text = str(text)
    style = _STYLES.get(text.split(",")[0]) or _STYLES.get(text)
    align = "" if tag == "th" or not _numeric(text) else "text-align:right;"
    attributes = f' style="{align}{style or ""}"' if (style or align) else ""
    return f"<{tag}{attributes}>{html.escape(text)}</{tag}>"


def _numeric(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def html_table(
    header: Sequence[str],
    rows: Iterable[Sequence[object]],
    caption: str | None = None,
) -> str:
    """An HTML table of text cells (escaped); numbers right-aligned, "pass"/"FAIL"/"no" in colour."""
    parts = ['<table class="rolldesign">']
    if caption:
        parts.append(f'<caption style="text-align:left;font-weight:600">{html.escape(caption)}</caption>')
    parts.append("<thead><tr>" + "".join(_cell(h, "th") for h in header) + "</tr></thead><tbody>")
    parts += ["<tr>" + "".join(_cell(c) for c in row) + "</tr>" for row in rows]
    parts.append("</tbody></table>")
    return "".join(parts)


def html_sections(*sections: str, notes: Sequence[str] = ()) -> str:
    """Tables one under the other, then the notes as a list (each escaped)."""
    body = "".join(f'<div style="margin-bottom:0.8em">{s}</div>' for s in sections if s)
    if notes:
        body += "<ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in notes) + "</ul>"
    return f"<div>{body}</div>"


def format_number(value: float) -> str:
    """A value for a table: 4 significant digits, "undefined" for NaN or inf."""
    if not math.isfinite(value):
        return "undefined"
    return f"{value:.4g}" if abs(value) < 1e5 else f"{value:.4e}"


def flag_cell(name: str, value: float) -> str:
    """A flag (1.0/0.0) as a table cell: "yes"/"no", marked where it warns (`QUIET_WHEN_FALSE`,
    `WARNING_WHEN_TRUE`)."""
    if value:
        return "yes: warning" if name in WARNING_WHEN_TRUE else "yes"
    return "no" if name in QUIET_WHEN_FALSE else "no: undefined"


def flag_problems(flags: dict[str, float]) -> list[str]:
    """The flags of ``flags`` that warn: ``"name = 0"`` or ``"name = 1"``."""
    return [f"{n} = {int(bool(v))}" for n, v in flags.items() if flag_cell(n, v).endswith(("undefined", "warning"))]


__all__ = [
    "EXTRA",
    "QUIET_WHEN_FALSE",
    "WARNING_WHEN_TRUE",
    "MissingExtraError",
    "flag_cell",
    "flag_problems",
    "format_number",
    "html_sections",
    "html_table",
    "optional",
]
