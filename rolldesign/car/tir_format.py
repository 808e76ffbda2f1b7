"""The text of a ``.tir`` property file: sections, ``KEY = value`` lines and free text (an input layer).

`parse` reads what every dialect of the format shares (docs/tyres.md, "The file"): ``[SECTION]``
headers, ``KEY = value`` lines, ``$`` and ``!`` comments outside quotes, tabs, MDI header blocks such as
``(COMMENTS)`` with their ``{comment_string}`` lines, ``{...}`` tables (``[SHAPE]``,
``[DEFLECTION_LOAD_CURVE]``) and repeated or unknown sections. Values are kept as written and turned
into numbers only when the model uses them (`PropertyFile.value`), so an unused key with an empty or odd
value does not matter, while a used key given twice with two values is an error naming both lines.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InputError

_SECTION = re.compile(r"^\[\s*([A-Za-z0-9_]+)\s*\]$")
_ASSIGNMENT = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(.*)$")
_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eEdD][+-]?\d+)?$")

#: The sections the model reads: every line of theirs must be ``KEY = value`` (a stray line there could
#: hide a coefficient); other sections may hold anything.
STRICT = frozenset(
    {"UNITS", "MODEL", "OPERATING_CONDITIONS", "VERTICAL", "SCALING_COEFFICIENTS", "LATERAL_COEFFICIENTS"}
)


@dataclass(frozen=True)
class Entry:
    """One ``KEY = value`` line: the value as written (comment stripped) and its line number."""

    raw: str
    line: int


@dataclass
class PropertyFile:
    """A parsed ``.tir`` file: section name -> key -> every line that gives the key (upper-case names).

    ``lines`` of a section are the line numbers of its headers (a section may be repeated); ``free_text``
    holds (line, text) of comments and non-``KEY = value`` lines (where a file states its axis system).
    """

    path: Path
    sections: dict[str, dict[str, list[Entry]]] = field(default_factory=dict)
    lines: dict[str, list[int]] = field(default_factory=dict)
    free_text: list[tuple[int, str]] = field(default_factory=list)

    def has(self, section: str, key: str) -> bool:
        return key in self.sections.get(section, {})

    def entry(self, section: str, key: str) -> Entry | None:
        """The line that gives ``key`` in ``section`` (None when absent); one value given twice is fine,
        two different values are an `InputError` naming the second line."""
        entries = self.sections.get(section, {}).get(key)
        if not entries:
            return None
        first = entries[0]
        for other in entries[1:]:
            if _value(other.raw) != _value(first.raw):
                raise InputError(
                    f"{self.path}:{other.line}: {key} repeated in [{section}] with another value "
                    f"({other.raw!r}; first {first.raw!r} at line {first.line}): expected one value"
                )
        return first

    def value(self, section: str, key: str) -> float | str | None:
        """The value of ``key`` in ``section``: a float, a string, or None when absent."""
        entry = self.entry(section, key)
        if entry is None:
            return None
        where = f"{self.path}:{entry.line}: {key}"
        if not entry.raw:
            raise InputError(f"{where}: missing value (expected a number or a quoted string)")
        if entry.raw[0] in "'\"" and (len(entry.raw) < 2 or entry.raw[-1] != entry.raw[0]):
            raise InputError(f"{where} = {entry.raw}: unterminated string (expected a closing {entry.raw[0]})")
        if entry.raw[0] not in "'\"" and (" " in entry.raw or "\t" in entry.raw):
            raise InputError(f"{where} = {entry.raw}: expected one number or a quoted string")
        return _value(entry.raw)

    def number(self, section: str, key: str) -> float | None:
        """The value of ``key`` as a number (None when absent); a string is an `InputError`."""
        value = self.value(section, key)
        if value is not None and not isinstance(value, float):
            line = self.entry(section, key).line
            raise InputError(f"{self.path}:{line}: [{section}] {key} = {value!r}: expected a number")
        return value

    def line_of(self, section: str, key: str | None = None) -> int | None:
        """The line of ``key`` in ``section`` (or of the section's first header)."""
        if key is None:
            return self.lines[section][0] if section in self.lines else None
        entries = self.sections.get(section, {}).get(key)
        return entries[0].line if entries else None


def _value(raw: str) -> float | str:
    """A number (a Fortran ``D`` exponent allowed), a quoted string (unquoted, stripped) or a bare word."""
    if raw[:1] in ("'", '"') and len(raw) >= 2 and raw[-1] == raw[0]:
        return raw[1:-1].strip()
    if _NUMBER.match(raw):
        return float(raw.replace("d", "e").replace("D", "e"))
    return raw


def _split_comment(text: str) -> tuple[str, str]:
    """(``text`` before a ``$``/``!`` comment outside quotes, the comment)."""
    quote = None
    for i, ch in enumerate(text):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch in "$!":
            return text[:i], text[i + 1 :]
    return text, ""


def parse(path: Path, text: str) -> PropertyFile:
    """The sections, entries and free text of a property file's ``text``.

    Raises
    ------
    InputError
        ``KEY = value`` before any section header, no section at all, or a line of a section the model
        reads (`STRICT`) that is not ``KEY = value``.
    """
    parsed = PropertyFile(path)
    current: str | None = None
    for number, raw_line in enumerate(text.splitlines(), start=1):
        content, comment = _split_comment(raw_line)
        if comment.strip():
            parsed.free_text.append((number, comment.strip()))
        line = content.strip()
        if not line:
            continue
        header = _SECTION.match(line)
        if header:
            current = header.group(1).upper()
            parsed.lines.setdefault(current, []).append(number)
            parsed.sections.setdefault(current, {})
            continue
        assignment = _ASSIGNMENT.match(line)
        if current is None:
            what = f"{assignment.group(1)} = ..." if assignment else repr(line[:40])
            raise InputError(f"{path}:{number}: {what} before any [SECTION] header: not a tyre property file (.tir)")
        if assignment is None:
            if current in STRICT:
                raise InputError(f"{path}:{number}: [{current}] {line[:40]!r}: expected KEY = value")
            parsed.free_text.append((number, line))  # a (COMMENTS) block, a {...} table, a row of numbers
            continue
        key = assignment.group(1).upper()
        raw = assignment.group(2).strip()
        parsed.sections[current].setdefault(key, []).append(Entry(raw, number))
        if "AXIS" in key or "COORDINATE" in key:
            parsed.free_text.append((number, f"{key} {raw}"))
    if not parsed.lines:
        raise InputError(f"{path}: no [SECTION] headers: not a tyre property file (.tir)")
    return parsed


def read_text(path: Path) -> str:
    """The file's text (UTF-8, else Latin-1), or a one-line `InputError`."""
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a directory, expected a tyre property file (.tir)") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read the file ({exc.strerror or exc})") from None
    except ValueError:
        raise InputError(f"{str(path)!r}: not a usable file name") from None
    if b"\0" in raw:
        line = raw[: raw.index(b"\0")].count(b"\n") + 1
        raise InputError(f"{path}:{line}: binary data: not a tyre property file (.tir)")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        return raw.decode("latin-1")  # property files are ASCII; tolerate an accented comment
