"""Values with units, as shuttlectl takes them: "4cm", "40lb", "2hz", ranges
"1.5cm:10cm:0.5cm" and lists "0,40lb,80lb". The same tables as
client/cli/units.cc, but a bare number other than 0 is refused with a hint
("0.04: no unit; did you mean 0.04m or 4cm?") unless allow_bare=True, which
reads it in the table's canonical unit (m, kg, Hz, rpm, rpm/s, ms, s): "0.04" is
too easily meant as 4 cm, or "4" as 4 cm. Zero is zero in any unit."""

import math
import re

_PI = math.pi

LENGTH = {"": 1.0, "m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "in": 0.0254}
MASS = {"": 1.0, "kg": 1.0, "g": 1e-3, "lb": 0.45359237, "lbs": 0.45359237}
RATE = {"": 1.0, "hz": 1.0, "khz": 1e3, "cpm": 1.0 / 60.0}
SPEED = {"": 1.0, "rpm": 1.0, "rps": 60.0, "rad/s": 30.0 / _PI}
ACCELERATION = {"": 1.0, "rpm/s": 1.0, "rps/s": 60.0, "rad/s^2": 30.0 / _PI, "rad/s2": 30.0 / _PI}
TIME_MS = {"": 1.0, "ms": 1.0, "s": 1e3, "us": 1e-3}
DURATION_S = {"": 1.0, "s": 1.0, "ms": 1e-3, "min": 60.0, "h": 3600.0}

# (table, its canonical unit, the other unit a bare number's hint offers)
_HINT_UNITS = ((LENGTH, "m", "cm"), (MASS, "kg", "lb"), (RATE, "hz", "cpm"),
               (SPEED, "rpm", "rad/s"), (ACCELERATION, "rpm/s", "rps/s"), (TIME_MS, "ms", "s"),
               (DURATION_S, "s", "min"))

_NUMBER = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(.*?)\s*$")


def _no_unit(number_text, units):
    """The error of a bare number: the number read in the canonical unit, and
    the same quantity in the hint's other unit ("0.04m or 4cm")."""
    for table, canonical, other in _HINT_UNITS:
        if table is units:
            converted = float(number_text) * units[canonical] / units[other]
            return ValueError(f"{number_text}: no unit; did you mean {number_text}{canonical} "
                              f"or {converted:.4g}{other}?")
    return ValueError(f"{number_text}: no unit (accepted: {', '.join(u for u in units if u)})")


def parse_quantity(text, units, allow_bare=False):
    """Parses "<number><unit>" into the canonical unit of the `units` table.
    A bare number is refused (ValueError with a hint) unless it is 0 or
    `allow_bare`, which reads it in the canonical unit."""
    match = _NUMBER.match(text)
    if not match:
        raise ValueError(f"'{text}': expected a number with a unit "
                         f"({', '.join(u for u in units if u)})")
    number = float(match.group(1))
    unit = match.group(2).lower()
    if unit == "" and number != 0.0 and not allow_bare:
        raise _no_unit(match.group(1), units)
    if unit not in units:
        raise ValueError(f"'{text}': unknown unit '{unit}' "
                         f"(accepted: {', '.join(u for u in units if u)})")
    return number * units[unit]


def parse_values(text, units, allow_bare=False):
    """Parses a range "start:stop:step" into a (start, stop, step) tuple, or a
    list "a,b,c" into a list of floats (each as parse_quantity)."""
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ValueError(f"'{text}': a range is start:stop:step")
        start, stop, step = (parse_quantity(p, units, allow_bare) for p in parts)
        if not step > 0:
            raise ValueError(f"'{text}': the step must be > 0")
        if stop < start:
            raise ValueError(f"'{text}': stop is below start")
        return (start, stop, step)
    return [parse_quantity(p, units, allow_bare) for p in text.split(",")]


def expand(values, max_count=100000):
    """Returns the values of parse_values' result (a range expanded, stop included)."""
    if isinstance(values, tuple):
        start, stop, step = values
        count = math.floor((stop - start) / step + 1e-9) + 1
        if count > max_count:
            raise ValueError(f"range {values} holds {count} values, more than {max_count}")
        return [start + i * step for i in range(count)]
    return list(values)


def parse_rate(text, allow_bare=False):
    """Parses "max" (returns None) or a rate in Hz (as parse_quantity)."""
    if text.strip().lower() == "max":
        return None
    return parse_quantity(text, RATE, allow_bare)


def parse_duty(text, allow_bare=False):
    """Parses a max rate's duty: "continuous" (any case; returned as is) or
    a run's length from cold with its unit, "2h", "90min", "600s" (returned
    in s, as parse_quantity with DURATION_S). ValueError for anything else,
    or a length that is not > 0."""
    if text.strip().lower() == "continuous":
        return "continuous"
    try:
        seconds = parse_quantity(text, DURATION_S, allow_bare)
    except ValueError as error:
        raise ValueError(f"{error}; a duty is 'continuous' or a duration, e.g. 2h or 600s") \
            from None
    if not seconds > 0.0 or math.isinf(seconds):
        raise ValueError(f"'{text}': a duty's duration must be > 0 (e.g. 2h or 600s)")
    return seconds
