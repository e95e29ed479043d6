"""Gear data: attributes over settings over tooth system, each checked for its unit.

A gear's module, pressure angle, helix, face width, profile shift and tooth system
come from its own attributes, else the train's (or component's) settings, else the
tooth system; diametral pitch is the IPS alternative to the module (m = 1/P_d).
"""

from __future__ import annotations

from dataclasses import field
from typing import Callable

import sympy

from gearlang.diagnostics import Diagnostics, Label, did_you_mean, error
from gearlang.model import Gear, GearKind, Hand, ToothSystem
from gearlang.records import dataclass
from gearlang.semantics.expressions import Evaluator, Value, expect_kind, kind_word
from gearlang.source import Span
from gearlang.syntax import ast


GEAR_ATTRIBUTES = ("teeth", "module", "diametral_pitch", "pressure_angle", "helix", "hand",
                   "face_width", "profile_shift", "tooth_system")
GEAR_FLAGS = ("noncircular", "herringbone")
SETTING_KEYS = ("module", "diametral_pitch", "pressure_angle", "face_width", "helix", "hand",
                "tooth_system", "profile_shift", "backlash", "friction")

_EXAMPLES = {"teeth": "teeth = 24", "module": "module = 2mm", "diametral_pitch": "diametral_pitch = 10/in",
             "pressure_angle": "pressure_angle = 20deg", "helix": "helix = 20deg",
             "face_width": "face_width = 20mm", "profile_shift": "profile_shift = 0.25",
             "backlash": "backlash = 0.05mm"}
_KINDS = {"module": ("length",), "diametral_pitch": ("inverse_length", "count"),
          "pressure_angle": ("angle",), "helix": ("angle",), "face_width": ("length",),
          "profile_shift": ("count",), "backlash": ("length",)}


def example(key: str, setting: bool) -> str:
    """How to write `key` where it went wrong: `module 2mm` as a setting (a statement),
    `module = 2mm` as a gear attribute."""
    text = _EXAMPLES[key]
    return text.replace(" = ", " ", 1) if setting else text


@dataclass
class Setting:
    """A default as written: its AST, its span, and the scope it is evaluated in (the
    scope that wrote it, not the component that inherits it)."""

    node: ast.Expr
    span: Span
    evaluate: Evaluator
    lookup_tooth_system: Callable[[ast.Ref], ToothSystem | None]
    tooth_system_names: Callable[[], list[str]]


@dataclass
class Settings:
    """Settings of one scope, falling back to the enclosing scope's."""

    own: dict[str, Setting] = field(default_factory=dict)
    parent: "Settings | None" = None

    def get(self, key: str) -> Setting | None:
        if key in self.own:
            return self.own[key]
        return self.parent.get(key) if self.parent else None


def word(node: ast.Expr | None) -> str | None:
    """A bare word such as `right` or `bevel` written where a name is expected."""
    if isinstance(node, ast.NameExpr) and len(node.ref.parts) == 1:
        return node.ref.parts[0].text
    return None


@dataclass
class GearBuilder:
    """Turns one `gear`/`ring`/`rack` declaration into a model.Gear."""

    diagnostics: Diagnostics
    evaluate: Evaluator
    settings: Settings
    lookup_tooth_system: Callable[[ast.Ref], ToothSystem | None]
    tooth_system_names: Callable[[], list[str]]
    default_tooth_system: ToothSystem

    def build(self, decl: ast.GearDecl, name: str, body: str, noncircular_mesh: bool) -> Gear:
        if decl.kind.text == "worm":
            from gearlang.semantics.mechanism.worms import build_worm
            return build_worm(self, decl, name, body)
        kind = {"gear": GearKind.EXTERNAL, "ring": GearKind.INTERNAL, "rack": GearKind.RACK}[decl.kind.text]
        attrs: dict[str, ast.Attr] = {}
        flags: set[str] = set()
        for attr in decl.attrs:
            key = attr.name.text
            if attr.value is None:
                if key in GEAR_FLAGS:
                    flags.add(key)
                    continue
                self._unknown(attr, flag=True)
                continue
            if key not in GEAR_ATTRIBUTES:
                self._unknown(attr, flag=False)
                continue
            if key in attrs:
                self.diagnostics.add(error(
                    "duplicate-attribute", f"`{key}` is given twice", attr.span,
                    labels=(Label(attrs[key].span, "first given here"),), help="keep one of them"))
                continue
            attrs[key] = attr
        spans: dict[str, Span] = {}

        own = Setting(ast.Number(0, decl.span), decl.span, self.evaluate,  # type: ignore[arg-type]
                      self.lookup_tooth_system, self.tooth_system_names)

        def source(key: str) -> tuple[ast.Expr, Span, Setting] | None:
            if key in attrs:
                node = attrs[key].value
                assert node is not None, key   # a flag (no value) never enters attrs
                spans[key] = node.span
                return node, node.span, own
            setting = self.settings.get(key)
            if setting is not None:
                spans[key] = setting.span
                return setting.node, setting.span, setting
            return None

        def quantity(key: str) -> sympy.Expr | None:
            found = source(key)
            if found is None:
                return None
            value = found[2].evaluate(found[0])
            if not expect_kind(value, _KINDS[key], f"`{key}`", self.diagnostics,
                               example(key, setting=found[2] is not own)):
                return None
            return value.expr

        system = self._tooth_system(source("tooth_system"))
        teeth = self._teeth(attrs.get("teeth"), decl, name, noncircular_mesh or "noncircular" in flags)
        if "teeth" in attrs:
            spans["teeth"] = attrs["teeth"].value.span  # type: ignore[union-attr]

        module, pitch_spec = self._tooth_size(attrs, quantity, spans)
        pressure = quantity("pressure_angle")
        if pressure is None:
            pressure = system.pressure_angle
        elif pressure.is_number and not (0 < pressure < sympy.pi / 4):
            self._range("pressure_angle", spans, "a pressure angle between 0 and 45 degrees", "20deg",
                        "pressure_angle" not in attrs)
            pressure = system.pressure_angle
        helix = quantity("helix")
        if helix is None:
            helix = sympy.Integer(0)
        elif helix.is_number and not (0 <= helix < sympy.pi * 4 / 9):
            # the angle is a size; `hand` says which way it leans (a negative angle beside a
            # hand said it twice, and gave a negative lead and base helix)
            self._range("helix", spans, "a helix angle from 0 to 80 degrees (its lean is `hand`)",
                        "20deg" if helix >= 0 else f"{sympy.sstr(-helix * 180 / sympy.pi)}deg",
                        "helix" not in attrs)
            helix = sympy.Integer(0)
        hand = self._hand(source("hand"), "hand" not in attrs)
        face_width = quantity("face_width")
        if face_width is not None and face_width.is_number and face_width <= 0:
            self._range("face_width", spans, "a positive face width", "20mm",
                        "face_width" not in attrs)
            face_width = None
        shift = quantity("profile_shift")
        if shift is None:
            shift = sympy.Integer(0)
        return Gear(name=name, body=body, kind=kind, teeth=teeth, module=module,
                    pitch_spec=pitch_spec, pressure_angle=pressure, helix_angle=helix,
                    hand=hand, herringbone="herringbone" in flags, face_width=face_width,
                    profile_shift=shift, tooth_system=system,
                    noncircular=noncircular_mesh or "noncircular" in flags,
                    span=decl.name.span, attribute_spans=spans)

    # ------------------------------------------------------------ pieces
    def _unknown(self, attr: ast.Attr, flag: bool) -> None:
        key = attr.name.text
        known = GEAR_FLAGS if flag else GEAR_ATTRIBUTES
        hint = did_you_mean(key, GEAR_ATTRIBUTES + GEAR_FLAGS)
        self.diagnostics.add(error(
            "unknown-attribute", f"gears have no {'flag' if flag else 'attribute'} `{key}`",
            attr.name.span, label="not a gear attribute",
            help=hint or ("flags: " if flag else "attributes: ") + ", ".join(known)))

    def _range(self, key: str, spans: dict[str, Span], what: str, example: str,
               setting: bool = False) -> None:
        written = f"{key} {example}" if setting else f"{key} = {example}"
        self.diagnostics.add(error("value-out-of-range", f"`{key}` needs {what}", spans.get(key),
                                   help=f"write e.g. `{written}`"))

    def _teeth(self, attr: ast.Attr | None, decl: ast.GearDecl, name: str, noncircular: bool) -> sympy.Expr | None:
        if attr is None:
            if not noncircular:
                self.diagnostics.add(error(
                    "missing-teeth", f"gear `{name}` has no tooth count", decl.name.span,
                    label="needs `teeth = ...`",
                    help="add `teeth = 24` (a noncircular gear may omit it: `noncircular`)"))
            return None
        value = self.evaluate(attr.value)  # type: ignore[arg-type]
        if not value.ok:
            return None
        if value.kind != "count":
            self.diagnostics.add(error(
                "unit-mismatch", f"a tooth count is a bare number, found {kind_word(value.kind)}",
                value.span, label=f"this is {kind_word(value.kind)}", help="write `teeth = 24`"))
            return None
        return value.expr

    def _tooth_size(self, attrs, quantity, spans) -> tuple[sympy.Expr | None, str]:
        own_module, own_pitch = "module" in attrs, "diametral_pitch" in attrs
        if own_module and own_pitch:
            self.diagnostics.add(error(
                "conflicting-tooth-size", "both `module` and `diametral_pitch` are given",
                attrs["diametral_pitch"].span, labels=(Label(attrs["module"].span, "module given here"),),
                help="give one of them: the module in mm, or the diametral pitch in 1/in"))
        if own_pitch or (not own_module and self.settings.get("diametral_pitch") is not None
                         and (self.settings.get("module") is None
                              or self._nearer("diametral_pitch"))):
            if own_pitch:
                found = attrs["diametral_pitch"].value
                spans["diametral_pitch"] = found.span
                value = self.evaluate(found)
            else:
                setting = self.settings.get("diametral_pitch")
                assert setting is not None   # the condition above: not own_pitch, so it is set
                spans["diametral_pitch"] = setting.span
                value = setting.evaluate(setting.node)
            if not expect_kind(value, _KINDS["diametral_pitch"], "`diametral_pitch`",
                               self.diagnostics, example("diametral_pitch", not own_pitch)):
                return None, "diametral_pitch"
            pitch = pitch_from_value(value)
            if pitch.is_number and pitch <= 0:
                self._range("diametral_pitch", spans, "a positive diametral pitch", "10/in",
                            not own_pitch)
                return None, "diametral_pitch"
            return 1 / pitch, "diametral_pitch"
        module = quantity("module")
        if module is not None and module.is_number and module <= 0:
            self._range("module", spans, "a positive module", "2mm",
                        "module" not in attrs)
            return None, "module"
        return module, "module"

    def _nearer(self, key: str) -> bool:
        """True when `key` is set in a nearer scope than its alternative."""
        other = "module" if key == "diametral_pitch" else "diametral_pitch"
        s: Settings | None = self.settings
        while s is not None:
            if key in s.own:
                return True
            if other in s.own:
                return False
            s = s.parent
        return False

    def _hand(self, found: tuple[ast.Expr, Span, Setting] | None, setting: bool) -> Hand | None:
        if found is None:
            return None
        text = word(found[0])
        if text in ("left", "right"):
            return Hand(text)
        self.diagnostics.add(error("bad-value", "a helix hand is `left` or `right`", found[1],
                                   help="write `hand right`" if setting else "write `hand = right`"))
        return None

    def _tooth_system(self, found: tuple[ast.Expr, Span, Setting] | None) -> ToothSystem:
        if found is None:
            return self.default_tooth_system
        node, _, where = found
        if isinstance(node, ast.NameExpr):
            system = where.lookup_tooth_system(node.ref)
            if system is not None:
                return system
            names = where.tooth_system_names()
            exact = [q for q in names if "." in q and q.rpartition(".")[2] == node.ref.dotted]
            self.diagnostics.add(error(
                "unknown-tooth-system", f"no tooth system named `{node.ref.dotted}`", node.span,
                help=(f"it is imported as `{exact[0]}`: name it so" if exact else did_you_mean(node.ref.dotted, names))
                or _stdlib_import(node.ref.dotted) or "import one, e.g. `import std.tooth_systems.iso53`"))
            return self.default_tooth_system
        self.diagnostics.add(error("bad-value", "a tooth system is named, e.g. `iso53`", found[1],
                                   help="write `tooth_system iso53` after `import std.tooth_systems.iso53`"))
        return self.default_tooth_system


def _stdlib_import(name: str) -> str | None:
    """The import that brings a stdlib tooth system of this name into scope, if one exists
    (`agma_full_depth_20` was told to import iso53)."""
    from gearlang._paths import stdlib_dir

    if name.replace("_", "").isalnum() and (stdlib_dir() / "tooth_systems" / f"{name}.gear").is_file():
        return f"add `import std.tooth_systems.{name}` at the top of the file"
    import difflib

    stock = sorted(p.stem for p in (stdlib_dir() / "tooth_systems").glob("*.gear"))
    close = difflib.get_close_matches(name, stock, n=1, cutoff=0.6)
    if close:   # `iso35`: both the import and the name are needed
        return (f"did you mean the standard library's `{close[0]}`? add `import "
                f"std.tooth_systems.{close[0]}` at the top of the file and write `tooth_system {close[0]}`")
    return None


def pitch_from_value(value: Value) -> sympy.Expr:
    """A diametral pitch in 1/m: `10/in` as given, a bare number read as per inch."""
    if value.kind == "count":
        return value.scalar * sympy.Rational(5000, 127)
    return value.scalar
