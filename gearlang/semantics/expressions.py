"""Expressions -> exact sympy values with a kind (length, angle, speed, ...), node by node.

Nothing here parses text: each AST node maps to one sympy constructor, so a `.gear`
file can never run code (no eval, sympify or parse_expr anywhere).
"""

from __future__ import annotations

import re
from typing import Callable

import sympy

from gearlang import units
from gearlang.diagnostics import Diagnostics, did_you_mean, error
from gearlang.limits import current
from gearlang.model import MEASURE_NAMES
from gearlang.records import dataclass
from gearlang.source import Span
from gearlang.syntax import ast


_KIND_WORDS = {
    "count": "a bare number", "length": "a length", "angle": "an angle", "speed": "a speed", "linear_speed": "a linear speed",
    "torque": "a torque", "power": "a power", "force": "a force",
    "inverse_length": "a diametral pitch (per length)", "time": "a time", "list": "a list",
}


def kind_word(kind: str) -> str:
    return _KIND_WORDS.get(kind, kind)


@dataclass(frozen=True, slots=True)
class Value:
    """An evaluated expression: exact sympy value (SI) and its kind; `error` poisons."""

    expr: sympy.Expr | tuple["Value", ...]
    kind: str
    span: Span

    @property
    def ok(self) -> bool:
        return self.kind != "error"

    @property
    def scalar(self) -> sympy.Expr:
        """`expr` of a single value: read only where the kind has been checked (`_scalar`,
        `expect_kind`, a kind compared), which a list's never passes."""
        if isinstance(self.expr, tuple):
            raise TypeError(f"a list read as a single value at {self.span}")
        return self.expr


def poison(span: Span) -> Value:
    return Value(sympy.Integer(0), "error", span)


_FUNCTIONS: dict[str, tuple[Callable[..., sympy.Expr], tuple[str, ...], str]] = {
    # name: (sympy constructor, accepted argument kinds, result kind)
    "sin": (sympy.sin, ("angle", "count"), "count"),
    "cos": (sympy.cos, ("angle", "count"), "count"),
    "tan": (sympy.tan, ("angle", "count"), "count"),
    "asin": (sympy.asin, ("count",), "angle"),
    "acos": (sympy.acos, ("count",), "angle"),
    "atan": (sympy.atan, ("count",), "angle"),
    "sqrt": (sympy.sqrt, ("count",), "count"),
    "exp": (sympy.exp, ("count",), "count"),
    "log": (sympy.log, ("count",), "count"),
    "abs": (sympy.Abs, ("*",), "same"),
}

MATH_FUNCTIONS = frozenset(_FUNCTIONS)
CONSTANTS = {"pi": sympy.pi}


class Evaluator:
    """Evaluates AST expressions; `lookup` resolves a name to a Value or None."""

    def __init__(self, lookup: Callable[[ast.Ref], Value | None], diagnostics: Diagnostics,
                 known_names: Callable[[], list[str]] = lambda: []):
        self.lookup = lookup
        self.diagnostics = diagnostics
        self.known_names = known_names

    def __call__(self, node: ast.Expr, depth: int = 0) -> Value:
        if depth > current().expression_depth:
            self.diagnostics.add(error("expression-too-deep", "this expression nests too deeply",
                                       node.span, help=f"keep expressions under {current().expression_depth} levels"))
            return poison(node.span)
        method = getattr(self, "_" + type(node).__name__)
        return method(node, depth + 1)

    # ------------------------------------------------------------ leaves
    def _Number(self, node: ast.Number, depth: int) -> Value:
        value = sympy.Rational(node.value.numerator, node.value.denominator)
        return self._checked(Value(value, "count", node.span))

    def _Quantity(self, node: ast.Quantity, depth: int) -> Value:
        unit = units.UNITS[node.unit]
        value = sympy.Rational(node.value.numerator, node.value.denominator) * unit.factor
        return self._checked(Value(value, unit.kind, node.span))

    def _NameExpr(self, node: ast.NameExpr, depth: int) -> Value:
        found = self.lookup(node.ref)
        if found is not None:
            return Value(found.expr, found.kind, node.span) if found.ok else poison(node.span)
        if len(node.ref.parts) == 1 and node.ref.dotted in CONSTANTS:
            return Value(CONSTANTS[node.ref.dotted], "count", node.span)
        hint = None if self.diagnostics.saturated else did_you_mean(node.ref.dotted, self.known_names())
        self.diagnostics.add(error(
            "unknown-name", f"no parameter named `{node.ref.dotted}`", node.span,
            label="not defined here",
            help=hint or f"declare it with `param {node.ref.parts[-1].text} = ...`"))
        return poison(node.span)

    def _ListExpr(self, node: ast.ListExpr, depth: int) -> Value:
        items = tuple(self(item, depth) for item in node.items)
        if any(not i.ok for i in items):
            return poison(node.span)
        return Value(items, "list", node.span)

    # ------------------------------------------------------------ operators
    def _Unary(self, node: ast.Unary, depth: int) -> Value:
        operand = self(node.operand, depth)
        if not operand.ok or not self._scalar(operand):
            return poison(node.span)
        return Value(-operand.scalar if node.op == "-" else operand.expr, operand.kind, node.span)

    def _Binary(self, node: ast.Binary, depth: int) -> Value:
        left, right = self(node.left, depth), self(node.right, depth)
        if not (left.ok and right.ok) or not (self._scalar(left) and self._scalar(right)):
            return poison(node.span)
        a, b = left.scalar, right.scalar
        if node.op in "+-":
            kind = self._same_kind(left, right, node)
            if kind is None:
                return poison(node.span)
            return self._checked(Value(a + b if node.op == "+" else a - b, kind, node.span))
        if node.op == "*":
            kind = units.multiply_kinds(left.kind, right.kind)
            if kind is None:
                return self._no_meaning(node, left, right, "multiply")
            return self._checked(Value(a * b, kind, node.span))
        if node.op == "/":
            if b == 0:
                self.diagnostics.add(error("division-by-zero", "division by zero", node.right.span,
                                           label="this is zero", help="check the divisor"))
                return poison(node.span)
            kind = units.divide_kinds(left.kind, right.kind)
            if kind is None:
                return self._no_meaning(node, left, right, "divide")
            return self._checked(Value(a / b, kind, node.span))
        return self._power(node, left, right)

    def _power(self, node: ast.Binary, left: Value, right: Value) -> Value:
        if left.kind != "count" or right.kind != "count":
            bad = left if left.kind != "count" else right
            self.diagnostics.add(error(
                "unit-mismatch", f"`^` works on bare numbers, not on {kind_word(bad.kind)}",
                bad.span, label=f"this is {kind_word(bad.kind)}",
                help="raise plain numbers only; write lengths as products"))
            return poison(node.span)
        exponent = right.scalar
        if exponent.is_number and (abs(exponent) > current().exponent):
            self.diagnostics.add(error(
                "number-too-large", f"exponent {exponent} is larger than {current().exponent}",
                right.span, help="use a smaller exponent"))
            return poison(node.span)
        if exponent.is_number and left.scalar.free_symbols and abs(exponent) > current().symbolic_exponent:
            self.diagnostics.add(error(
                "expression-too-complex", f"a parameter raised to the power {exponent}",
                node.span, label="too large a power of a symbol",
                help=f"keep powers of parameters within {current().symbolic_exponent}; give the "
                     "parameter a value if the result is a number"))
            return poison(node.span)
        if not exponent.is_number:
            self.diagnostics.add(error(
                "expression-too-complex", "an exponent that is itself a parameter", right.span,
                help="raise to a plain number"))
            return poison(node.span)
        if left.expr == 0 and exponent.is_number and exponent < 0:
            self.diagnostics.add(error("division-by-zero", "zero to a negative power divides by zero",
                                       node.span, help="check the base and the exponent"))
            return poison(node.span)
        if left.expr == 0 and exponent == 0:
            self.diagnostics.add(error("domain-error", "0^0 has no agreed value", node.span,
                                       help="write the value you mean (1, usually)"))
            return poison(node.span)
        return self._checked(Value(left.scalar ** exponent, "count", node.span))

    def _Call(self, node: ast.Call, depth: int) -> Value:
        name = node.func.text
        if name not in _FUNCTIONS and name in MEASURE_NAMES:
            call = node.span.text.strip()
            self.diagnostics.add(error(
                "unknown-function", f"`{name}` is a measure, not a function: it cannot be part of an "
                "expression here", node.func.span, label="a measure inside arithmetic",
                notes=("a `require` compares one measure, whole, with a value; only a `search` "
                       "objective computes with measures",),
                help=f"put `{call}` alone on one side of the comparison and move the arithmetic "
                     "to the other"))
            return poison(node.span)
        if name not in _FUNCTIONS:
            self.diagnostics.add(error(
                "unknown-function", f"no function named `{name}`", node.func.span,
                label="not a function here",
                help=did_you_mean(name, _FUNCTIONS) or
                "functions: " + ", ".join(sorted(_FUNCTIONS))))
            return poison(node.span)
        constructor, accepts, result = _FUNCTIONS[name]
        if len(node.args) != 1 or not isinstance(node.args[0], ast.ArgExpr):
            self.diagnostics.add(error("wrong-arguments", f"`{name}` takes one argument",
                                       node.span, help=f"write `{name}(x)`"))
            return poison(node.span)
        arg = self(node.args[0].expr, depth)
        if not arg.ok or not self._scalar(arg):
            return poison(node.span)
        if "*" not in accepts and arg.kind not in accepts:
            self.diagnostics.add(error(
                "unit-mismatch", f"`{name}` takes {' or '.join(kind_word(k) for k in accepts)}, "
                f"not {kind_word(arg.kind)}", arg.span, label=f"this is {kind_word(arg.kind)}",
                help=f"pass {kind_word(accepts[0])} to `{name}`"))
            return poison(node.span)
        if name in ("log", "sqrt") and arg.scalar.is_number and arg.scalar.is_negative:
            self.diagnostics.add(error("domain-error", f"`{name}` of a negative number",
                                       arg.span, help="pass a positive number"))
            return poison(node.span)
        kind = arg.kind if result == "same" else result
        return self._checked(Value(constructor(arg.expr), kind, node.span))

    # ------------------------------------------------------------ helpers
    def _scalar(self, value: Value) -> bool:
        if value.kind == "list":
            self.diagnostics.add(error("unit-mismatch", "a list cannot be used in arithmetic",
                                       value.span, help="use one element of the series"))
            return False
        return True

    def _same_kind(self, left: Value, right: Value, node: ast.Binary) -> str | None:
        if left.kind == right.kind:
            return left.kind
        pair = {left.kind, right.kind}
        if pair == {"angle", "count"}:  # radians are plain numbers in SI
            return "angle"
        self.diagnostics.add(error(
            "unit-mismatch", f"cannot {'add' if node.op == '+' else 'subtract'} "
            f"{kind_word(right.kind)} {'to' if node.op == '+' else 'from'} {kind_word(left.kind)}",
            node.span, label="these have different units",
            help="give both sides the same kind of unit, e.g. `2mm + 0.5mm`"))
        return None

    def _no_meaning(self, node: ast.Binary, left: Value, right: Value, verb: str) -> Value:
        self.diagnostics.add(error(
            "unit-mismatch", f"cannot {verb} {kind_word(left.kind)} by {kind_word(right.kind)}",
            node.span, label="no unit gearlang knows comes out of this",
            help=_mended(node) or "write quantities in the units the setting expects, e.g. `2mm`, `20deg`"))
        return poison(node.span)

    def _checked(self, value: Value) -> Value:
        expr = value.expr
        if isinstance(expr, sympy.Basic) and (
                expr.has(sympy.zoo, sympy.oo, -sympy.oo, sympy.nan)
                or (expr.is_number and expr.is_extended_real is False)):
            self.diagnostics.add(error(
                "domain-error", "this has no finite real value", value.span,
                label=f"comes to {sympy.sstr(expr)}",
                help="check the arguments of log, sqrt, asin, acos and the divisors"))
            return poison(value.span)
        digits = current().digits
        if isinstance(expr, sympy.Rational) and (len(str(abs(expr.p))) > digits or len(str(expr.q)) > digits):
            small = len(str(expr.q)) > digits and abs(expr) < 1
            self.diagnostics.add(error("number-too-large", f"this number is too {'small' if small else 'large'} "
                                       "to work with", value.span,
                                       help=f"keep numbers under {digits} digits (in SI units: metres, radians)"))
            return poison(value.span)
        if isinstance(expr, sympy.Basic) and not expr.is_Rational and expr.has(sympy.exp, sympy.Pow) \
                and expr.is_number and _huge(expr, digits):
            self.diagnostics.add(error("number-too-large", "this number is too large to work with",
                                       value.span, label="more than 10^%d" % digits,
                                       help=f"keep numbers under {digits} digits"))
            return poison(value.span)
        return value


def _huge(expr: sympy.Basic, digits: int) -> bool:
    """Whether a closed form (exp(10^6), 10^(10^3) as a power of pi ...) exceeds 10^digits:
    a float there is inf, or has lost every digit."""
    try:
        size = abs(complex(sympy.N(expr, 15)))
    except (TypeError, ValueError, OverflowError):
        return False
    return not size < 10.0 ** digits


def expect_kind(value: Value, kinds: tuple[str, ...], what: str, diagnostics: Diagnostics,
                example: str) -> bool:
    """Check a value's kind where `what` (e.g. "`module`") needs one of `kinds`."""
    if not value.ok:
        return False
    if value.kind in kinds:
        return True
    written = value.span.text.strip()
    if value.kind == "count" and re.fullmatch(r"\d+(\.\d+)?", written):
        # the user's own number with the unit the example shows: `center_distance = 61mm`
        example = re.sub(r"\d+(\.\d+)?(?=[A-Za-z]+$)", written, example)
    diagnostics.add(error(
        "unit-mismatch", f"{what} needs {' or '.join(kind_word(k) for k in kinds)}, "
        f"found {kind_word(value.kind)}", value.span, label=f"this is {kind_word(value.kind)}",
        help=f"write it like `{example}`"))
    return False


def _mended(node: ast.Binary) -> str:
    """`1/720rpm` read as 1 over a speed: the unit belongs to the quotient, `1rpm/720`."""
    right = node.right
    if node.op != "/" or not isinstance(right, ast.Quantity) or right.unit.startswith("/"):
        return ""
    number = right.span.text[: len(right.span.text) - len(right.unit)]
    left = node.left
    mended = (f"{left.span.text}{right.unit}/{number}" if isinstance(left, ast.Number)
              else f"({left.span.text})*1{right.unit}/{number}")
    return (f"`{node.span.text}` divides by {number}{right.unit} (a unit belongs to the number it "
            f"follows): write `{mended}`")
