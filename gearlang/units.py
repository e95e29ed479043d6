"""Units: SI inside, the user's units outside (convention 2 of ARCHITECTURE.md).

Every factor is exact and written from its definition (inch = 127/5000 m by the 1959
international yard and pound, pound = 0.45359237 kg, g0 = 9.80665 m/s^2, degree = pi/180
rad); tests/test_units.py checks each against sympy.physics.units, which gearlang no longer
imports at run time (it cost about 0.4 s of every process). `UNITS` maps each literal
suffix the grammar accepts to its exact SI factor and dimension.
"""

from __future__ import annotations


import sympy

from gearlang.records import dataclass


INCH_M = sympy.Rational(127, 5000)                                   # exactly 25.4 mm
FOOT_M = 12 * INCH_M
POUND_FORCE_N = sympy.Rational(45359237, 10**8) * sympy.Rational(980665, 10**5)  # lb * g0, exact


@dataclass(frozen=True, slots=True)
class Unit:
    """A literal suffix: exact factor to SI and the kind of quantity it measures."""

    suffix: str
    factor: sympy.Expr   # multiply the literal's number by this to get SI
    kind: str            # "length", "angle", "speed", "torque", "power", "force",
                         # "inverse_length", "time"


UNITS: dict[str, Unit] = {
    "mm": Unit("mm", sympy.Rational(1, 1000), "length"),
    "cm": Unit("cm", sympy.Rational(1, 100), "length"),
    "um": Unit("um", sympy.Rational(1, 10**6), "length"),
    "m": Unit("m", sympy.Integer(1), "length"),
    "in": Unit("in", INCH_M, "length"),
    "ft": Unit("ft", FOOT_M, "length"),
    "deg": Unit("deg", sympy.pi / 180, "angle"),
    "rad": Unit("rad", sympy.Integer(1), "angle"),
    "rev": Unit("rev", 2 * sympy.pi, "angle"),
    "rad/s": Unit("rad/s", sympy.Integer(1), "speed"),
    "rpm": Unit("rpm", sympy.pi / 30, "speed"),
    "rev/min": Unit("rev/min", sympy.pi / 30, "speed"),
    "rev/s": Unit("rev/s", 2 * sympy.pi, "speed"),
    "deg/s": Unit("deg/s", sympy.pi / 180, "speed"),
    "deg/min": Unit("deg/min", sympy.pi / 10800, "speed"),
    "m/s": Unit("m/s", sympy.Integer(1), "linear_speed"),     # a rack's speed
    "mm/s": Unit("mm/s", sympy.Rational(1, 1000), "linear_speed"),
    "ft/min": Unit("ft/min", FOOT_M / 60, "linear_speed"),
    "N*m": Unit("N*m", sympy.Integer(1), "torque"),
    "N*mm": Unit("N*mm", sympy.Rational(1, 1000), "torque"),
    "lbf*in": Unit("lbf*in", POUND_FORCE_N * INCH_M, "torque"),
    "lbf*ft": Unit("lbf*ft", POUND_FORCE_N * FOOT_M, "torque"),
    "W": Unit("W", sympy.Integer(1), "power"),
    "kW": Unit("kW", sympy.Integer(1000), "power"),
    "hp": Unit("hp", 550 * POUND_FORCE_N * FOOT_M, "power"),  # mechanical: 550 ft*lbf/s
    "N": Unit("N", sympy.Integer(1), "force"),
    "kN": Unit("kN", sympy.Integer(1000), "force"),
    "lbf": Unit("lbf", POUND_FORCE_N, "force"),
    "s": Unit("s", sympy.Integer(1), "time"),
    "min": Unit("min", sympy.Integer(60), "time"),
    "h": Unit("h", sympy.Integer(3600), "time"),
    "/in": Unit("/in", 1 / INCH_M, "inverse_length"),
    "/mm": Unit("/mm", sympy.Integer(1000), "inverse_length"),
}

# What each kind is measured in inside gearlang, for messages.
SI_NAME = {
    "length": "m", "angle": "rad", "speed": "rad/s", "linear_speed": "m/s", "torque": "N*m", "power": "W",
    "force": "N", "inverse_length": "1/m", "time": "s", "count": "",
}

# How kinds combine under * and /: (left, right) -> result. "count" is a bare number.
_PRODUCTS = {
    ("force", "length"): "torque", ("length", "force"): "torque",
    ("torque", "speed"): "power", ("speed", "torque"): "power",
    ("force", "linear_speed"): "power", ("linear_speed", "force"): "power",
    ("length", "inverse_length"): "count", ("inverse_length", "length"): "count",
    ("angle", "angle"): None,
}
_QUOTIENTS = {
    ("angle", "time"): "speed", ("power", "speed"): "torque", ("power", "torque"): "speed",
    ("torque", "length"): "force", ("torque", "force"): "length",
    ("length", "time"): "linear_speed", ("power", "force"): "linear_speed", ("power", "linear_speed"): "force",
    ("count", "length"): "inverse_length", ("count", "inverse_length"): "length",
}


def multiply_kinds(left: str, right: str) -> str | None:
    """The kind of a product, None when the product has no gearlang meaning."""
    if left == "count":
        return right
    if right == "count":
        return left
    return _PRODUCTS.get((left, right))


def divide_kinds(left: str, right: str) -> str | None:
    """The kind of a quotient, None when it has no gearlang meaning."""
    if right == "count":
        return left
    if left == right:
        return "count"
    return _QUOTIENTS.get((left, right))


# Display: SI value -> the user's unit.
def to_mm(metres: sympy.Expr) -> sympy.Expr:
    return sympy.nsimplify(metres * 1000) if isinstance(metres, sympy.Float) else metres * 1000


def to_deg(radians: sympy.Expr) -> sympy.Expr:
    return sympy.simplify(radians * 180 / sympy.pi)


def to_rpm(rad_per_s: sympy.Expr) -> sympy.Expr:
    return sympy.simplify(rad_per_s * 30 / sympy.pi)


def display_factor(unit: str) -> sympy.Expr:
    """Divide an SI value by this to show it in `unit`."""
    return UNITS[unit].factor
