"""What `pairs.py` hands on: one `Quantity` per figure and the `PairGeometry` of a mesh,
with `rows()` for the report's geometry table and `to_json()` for the `pairs` block of
the JSON contract (lengths in mm, angles in degrees; inches for IPS rows)."""

from __future__ import annotations

import functools
from dataclasses import field
from typing import TYPE_CHECKING, Any

import sympy

from gearlang.analysis.geometry.involute import ToothGeometry, is_num, num
from gearlang.model import Mesh, MeshKind
from gearlang.records import dataclass

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr
INCH = sympy.Rational(127, 5000)


@dataclass(frozen=True, slots=True)
class Quantity:
    """One figure of a pair: SI `exact` (None when transcendental) and its float, with the
    display unit the report and JSON use (mm, deg, 1/in, 1/mm, or "")."""

    key: str
    symbol: str
    description: str
    exact: Expr | None
    value: float | None
    unit: str
    equation: str = ""

    def display_exact(self) -> Expr | None:
        if self.exact is None:
            return None
        return self.exact * _SCALE[self.unit]

    def display_value(self) -> float | None:
        if self.exact is not None and self.exact.is_number:
            return num(self.exact * _SCALE[self.unit])
        return None if self.value is None else self.value * float(_SCALE[self.unit])


_SCALE: dict[str, Expr] = {"mm": sympy.Integer(1000), "deg": 180 / sympy.pi, "": sympy.Integer(1),
                           "1/in": INCH, "1/mm": sympy.Rational(1, 1000), "m/s": sympy.Integer(1),
                           "rad": sympy.Integer(1)}


@dataclass
class PairGeometry:
    """Everything `pairs.py` knows about one mesh, SI inside, mm/deg in `to_json()`."""

    mesh: Mesh
    kind: MeshKind
    a: str
    b: str
    pitch_spec: str
    tooth: dict[str, ToothGeometry] = field(default_factory=dict)
    quantities: list[Quantity] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    data: dict[str, Any] = field(default_factory=dict)

    # ---- access
    def q(self, key: str) -> Quantity | None:
        for quantity in self.quantities:
            if quantity.key == key:
                return quantity
        return None

    def value(self, key: str) -> float | None:
        """A figure in SI (metres, radians) as a float; None when unknown."""
        quantity = self.q(key)
        return None if quantity is None else quantity.value

    def exact(self, key: str) -> Expr | None:
        quantity = self.q(key)
        return None if quantity is None else quantity.exact

    @property
    def name(self) -> str:
        return self.mesh.name

    @property
    def contact_ratio(self) -> float | None:
        """The total contact ratio (Eq. 1.12): what `require contact_ratio(a -- b)` reads."""
        return self.value("contact_ratio_total")

    def contact_lengths(self) -> tuple[float, float] | None:
        """(recess, approach) in metres along the line of action, each from a tip to the
        pitch point and cut where the mate's involute starts: the figures the report prints
        (g_<gear1>, g_<gear2>) and the plot draws. None before the path is known."""
        recess, approach = self.value("recess_length"), self.value("approach_length")
        if recess is not None and approach is not None:
            return recess, approach
        parts = self.data.get("path_parts")
        return None if parts is None else (num(parts[0]), num(parts[1]))

    def tip_reach(self) -> tuple[float, float] | None:
        """(recess, approach) where the tips would reach if every flank were involute: longer
        than `contact_lengths` where a tip runs past the mate's involute start."""
        parts = self.data.get("path_parts_nominal") or self.data.get("path_parts")
        return None if parts is None else (num(parts[0]), num(parts[1]))

    @property
    def center_distance(self) -> Expr | None:
        quantity = self.q("center_distance")
        if quantity is None:
            return None
        return quantity.exact if quantity.exact is not None else (
            sympy.Float(quantity.value) if quantity.value is not None else None)

    def add(self, key: str, symbol: str, description: str, value: Expr | float | None, unit: str,
            equation: str = "") -> None:
        if value is None:
            return
        if isinstance(value, float):
            exact, flt = None, value
        elif isinstance(value, sympy.Float):
            exact, flt = None, float(value)
        elif is_num(value) and (value.has(sympy.Float) or _operations(value) > 30):
            exact, flt = None, num(value)
        elif is_num(value):
            exact, flt = value, num(value)
        else:
            exact, flt = value, None
        self.quantities.append(Quantity(key, symbol, description, exact, flt, unit, equation))

    # ---- output
    def rows(self) -> list[tuple[str, str, Expr | None, float | None, str]]:
        """(symbol, description, exact value or None, float, unit) in display units: mm, or
        inches when the spec gave a diametral pitch (IPS), deg, 1/in for P_d."""
        out = []
        inches = self.pitch_spec == "diametral_pitch"
        for q in self.quantities:
            exact, value, unit = q.display_exact(), q.display_value(), q.unit
            if inches and unit in ("mm", "1/mm"):
                factor = sympy.Rational(5, 127) if unit == "mm" else sympy.Rational(127, 5)
                exact = None if exact is None else exact * factor
                value = None if value is None else value * float(factor)
                unit = "in" if unit == "mm" else "1/in"
            out.append((q.symbol, q.description, exact, value, unit))
        return out

    def _j(self, key: str) -> float | str | None:
        quantity = self.q(key)
        if quantity is None:
            return None
        if quantity.value is None:
            return sympy.sstr(quantity.display_exact()) if quantity.exact is not None else None
        return quantity.display_value()

    def _stated_backlash(self) -> float | None:
        """The mesh's stated `backlash` in mm (the teeth's, a thickness allowance), or None."""
        stated = self.mesh.backlash
        return float(stated) * 1000 if stated is not None and getattr(stated, "is_number", False) else None

    def to_json(self) -> dict[str, Any]:
        """The `pairs` block of OUTPUT-CONTRACT.md (mm, deg); extra fields added freely."""
        j = self._j
        out: dict[str, Any] = {
            "a": self.a, "b": self.b, "kind": self.kind.value,
            "pitch_spec": self.pitch_spec,
            "ratio": self.data.get("ratio_str"),
            "center_distance": j("center_distance"),
            "reference_center_distance": j("reference_center_distance"),
            "pitch_radius": {"a": j("pitch_radius_a"), "b": j("pitch_radius_b")},
            "operating_pitch_radius": {"a": j("operating_pitch_radius_a"),
                                       "b": j("operating_pitch_radius_b")},
            "module": {"normal": j("module_normal"), "transverse": j("module_transverse")},
            "diametral_pitch": j("diametral_pitch"),
            "base_radius": {"a": j("base_radius_a"), "b": j("base_radius_b")},
            "tip_radius": {"a": j("tip_radius_a"), "b": j("tip_radius_b")},
            "root_radius": {"a": j("root_radius_a"), "b": j("root_radius_b")},
            "pressure_angle": {"normal": j("pressure_angle_normal"),
                               "transverse": j("pressure_angle_transverse"),
                               "operating": j("operating_pressure_angle")},
            "contact_ratio": {"transverse": j("contact_ratio_transverse"),
                              "axial": j("contact_ratio_axial"),
                              "total": j("contact_ratio_total")},
            "backlash": {"circumferential": j("backlash_circumferential"),
                         "normal": j("backlash_normal"),
                         "first_order": j("backlash_first_order"),
                         # the stated one thins the teeth; the three above the centre distance opens
                         "stated": self._stated_backlash()},
            "relative_curvature": j("relative_curvature"),
            "pitch_line_speed": j("pitch_line_speed"),
            "center_distance_for_backlash": j("center_distance_for_backlash"),
            "minimum_teeth": self.data.get("minimum_teeth"),
            "notes": list(self.notes),
        }
        if self.q("helix_angle") is not None:
            out["helix"] = {"angle": j("helix_angle"), "base": j("base_helix_angle"),
                            "hands": self.data.get("hands"),
                            "angular_offset": j("angular_offset"),
                            "axial_pitch": j("axial_pitch")}
        if self.q("shaft_angle") is not None:
            out["shaft_angle"] = j("shaft_angle")
        if self.kind is MeshKind.BEVEL:
            out["pitch_cone_angle"] = {"a": j("pitch_cone_angle_a"), "b": j("pitch_cone_angle_b")}
            out["cone_distance"] = j("cone_distance")
        extra = {k: v for k, v in self.data.items() if k.startswith("json_")}
        for key, value in extra.items():
            out[key[5:]] = value
        return out


@functools.lru_cache(maxsize=4096)
def _operations(value: sympy.Basic) -> int:
    """sympy.count_ops, once per expression: the same radii and angles come back in every
    pair of a twin set and in every re-analysis of a session (a tenth of the pair geometry)."""
    return int(sympy.count_ops(value))
