"""vibroBed: a minimal reader for OpenFOAM dictionaries (enough for frameMotionProperties).

Understands comments (// and /* */), nested ``name { ... }`` blocks and
``keyword value ...;`` entries; values are kept as strings (lists such as
``(0 1 0)`` stay one string).  No #include, macros or regular expressions:
the post-processing only needs a few scalars from the shared dictionaries.

License: GPL-3.0-or-later
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Union

from .errors import VibrobedError

FoamDict = dict[str, Union[str, "FoamDict"]]

_COMMENTS = re.compile(r"//[^\n]*|/\*.*?\*/", re.DOTALL)
_TOKENS = re.compile(r'"[^"]*"|[{};]|\([^;{}]*?\)|[^\s{};]+')


def parse_foam_dictionary(text: str) -> FoamDict:
    """Parse dictionary text into nested dicts of strings."""
    tokens = _TOKENS.findall(_COMMENTS.sub(" ", text))
    stack: list[FoamDict] = [{}]
    pending: list[str] = []
    for token in tokens:
        if token == "{":
            if len(pending) != 1:
                raise VibrobedError(f"malformed dictionary near '{' '.join(pending)} {{'")
            child: FoamDict = {}
            stack[-1][pending[0]] = child
            stack.append(child)
            pending = []
        elif token == "}":
            if len(stack) == 1:
                raise VibrobedError("malformed dictionary: unbalanced '}'")
            stack.pop()
            pending = []
        elif token == ";":
            if pending:
                stack[-1][pending[0]] = " ".join(pending[1:])
            pending = []
        else:
            pending.append(token)
    if len(stack) != 1:
        raise VibrobedError("malformed dictionary: missing '}'")
    return stack[0]


def read_foam_dictionary(path: Path) -> FoamDict:
    try:
        return parse_foam_dictionary(Path(path).read_text())
    except OSError as error:
        raise VibrobedError(f"cannot read {path}: {error.strerror}") from None


def frame_motion_start(case_dir: Path) -> float:
    """Time [s] at which the sinusoidal motion reaches full amplitude: startTime + rampPeriods / f.

    0 when the case has no sinusoidal motion or the entries are absent.
    """
    frequency = frame_motion_frequency(case_dir)
    if frequency is None:
        return 0.0
    coeffs = read_foam_dictionary(Path(case_dir) / "constant" / "frameMotionProperties")["sinusoidalCoeffs"]
    try:
        start = float(str(coeffs.get("startTime", "0")).split()[-1])
        ramp = float(str(coeffs.get("rampPeriods", "0")).split()[-1])
    except ValueError:
        raise VibrobedError("frameMotionProperties: startTime/rampPeriods are not numbers") from None
    return start + ramp / frequency


def frame_motion_frequency(case_dir: Path) -> float | None:
    """Vibration frequency [Hz] from constant/frameMotionProperties, None if not periodic.

    Only the ``sinusoidal`` model has a frequency; ``none`` and ``table`` give None.
    """
    path = Path(case_dir) / "constant" / "frameMotionProperties"
    if not path.is_file():
        return None
    entries = read_foam_dictionary(path)
    model = entries.get("frameMotion", "none")
    if model != "sinusoidal":
        return None
    coeffs = entries.get("sinusoidalCoeffs")
    if not isinstance(coeffs, dict) or "frequency" not in coeffs:
        raise VibrobedError(f"{path}: sinusoidalCoeffs has no 'frequency' entry")
    try:
        frequency = float(str(coeffs["frequency"]).split()[-1])
    except ValueError:
        raise VibrobedError(f"{path}: frequency '{coeffs['frequency']}' is not a number") from None
    if frequency <= 0:
        raise VibrobedError(f"{path}: frequency must be positive, got {frequency}")
    return frequency
