"""Values with units, as shuttlectl takes them: "4cm", "40lb", "2hz", ranges
"1.5cm:10cm:0.5cm" and lists "0,40lb,80lb". The same tables as
client/cli/units.cc: a bare number is in the canonical unit (m, kg, Hz,
rpm, rpm/s, ms)."""

import math
import re

_PI = math.pi

LENGTH = {"": 1.0, "m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "in": 0.0254}
MASS = {"": 1.0, "kg": 1.0, "g": 1e-3, "lb": 0.45359237, "lbs": 0.45359237}
RATE = {"": 1.0, "hz": 1.0, "khz": 1e3, "cpm": 1.0 / 60.0}
SPEED = {"": 1.0, "rpm": 1.0, "rps": 60.0, "rad/s": 30.0 / _PI}
ACCELERATION = {"": 1.0, "rpm/s": 1.0, "rps/s": 60.0, "rad/s^2": 30.0 / _PI, "rad/s2": 30.0 / _PI}
TIME_MS = {"": 1.0, "ms": 1.0, "s": 1e3, "us": 1e-3}

_NUMBER = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(.*?)\s*$")


def parse_quantity(text, units):
    """Parses "<number>[unit]" into the canonical unit of the `units` table."""
    match = _NUMBER.match(text)
    if not match:
        raise ValueError(f"'{text}': expected a number with an optional unit "
                         f"({', '.join(u for u in units if u)})")
    number = float(match.group(1))
    unit = match.group(2).lower()
    if unit not in units:
        raise ValueError(f"'{text}': unknown unit '{unit}' "
                         f"(accepted: {', '.join(u for u in units if u)})")
    return number * units[unit]


def parse_values(text, units):
    """Parses a range "start:stop:step" into a (start, stop, step) tuple, or a
    list "a,b,c" into a list of floats."""
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ValueError(f"'{text}': a range is start:stop:step")
        start, stop, step = (parse_quantity(p, units) for p in parts)
        if not step > 0:
            raise ValueError(f"'{text}': the step must be > 0")
        if stop < start:
            raise ValueError(f"'{text}': stop is below start")
        return (start, stop, step)
    return [parse_quantity(p, units) for p in text.split(",")]


def expand(values, max_count=100000):
    """Returns the values of parse_values' result (a range expanded, stop included)."""
    if isinstance(values, tuple):
        start, stop, step = values
        count = math.floor((stop - start) / step + 1e-9) + 1
        if count > max_count:
            raise ValueError(f"range {values} holds {count} values, more than {max_count}")
        return [start + i * step for i in range(count)]
    return list(values)


def parse_rate(text):
    """Parses "max" (returns None) or a rate in Hz."""
    if text.strip().lower() == "max":
        return None
    return parse_quantity(text, RATE)
