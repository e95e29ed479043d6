"""Math printers shared by the renderers: plain text, LaTeX and presentation MathML.

Speed symbols `w_<body>` print as omega_body and torques `T_<body>` as T_body in the
typeset formats; the text form keeps sympy's `str()` spelling so it matches the JSON.
Floats appear only here, when a value is shown (convention 1 of ARCHITECTURE.md).
"""

from __future__ import annotations

import html
import html.entities
import os
import re
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any, Iterable, Iterator, Mapping

import sympy

from gearlang.exact import as_expr  # noqa: F401 - re-exported for the renderers
from sympy.printing.mathml import MathMLPresentationPrinter
from sympy.printing.precedence import precedence
from sympy.printing.str import StrPrinter

from gearlang.report.derivation import Cell
from gearlang.report.names import Name

SymbolNames = Mapping[sympy.Symbol, tuple[str, str]]
"""symbol -> (base, subscript): `w_sun` -> ("omega", "sun")."""

_RELATION_TEXT = {"==": "=", "!=": "!=", "<": "<", "<=": "<=", ">": ">", ">=": ">="}
_LATEX_BASE = {"omega": r"\omega", "T": "T", "P": "P"}


def float_text(value: float) -> str:
    """A float for people: 6 significant digits (an exponent only for extreme sizes)."""
    return "0" if value == 0 else f"{value:.6g}"


def rounded(expr: sympy.Basic, digits: int = 6) -> sympy.Basic:
    """`expr` with each Float shown to `digits` significant digits (a profile-shifted pair's
    a_w is one: inv a_w has no closed form)."""
    floats = expr.atoms(sympy.Float) if isinstance(expr, sympy.Basic) else set()
    return expr.xreplace({f: sympy.Float(f, digits) for f in floats}) if floats else expr


def numeric(value: sympy.Basic) -> float | None:
    """The float of an exact value, or None when it still holds free symbols."""
    try:
        expr = as_expr(value)
    except TypeError:
        return None
    if getattr(expr, "free_symbols", None):
        return None
    if expr.is_Rational:
        return float(expr)  # correctly rounded p/q
    try:
        number = complex(sympy.N(expr, 30))
    except (TypeError, ValueError):
        return None
    if number.imag != 0:
        return None
    return float(number.real)


def _knows_sympy() -> bool:
    """Whether this sympy has the printer and ordering hooks TextPrinter's shortcuts were
    written against (sympy 1.12-1.14); without them it prints as StrPrinter itself does."""
    try:
        from sympy.core.exprtools import decompose_power  # noqa: F401
    except ImportError:
        return False
    return (hasattr(StrPrinter, "_as_ordered_terms") and hasattr(sympy.Expr, "_parse_order")
            and hasattr(StrPrinter(), "_print_level"))


_SHORTCUTS = _knows_sympy()


class TextPrinter(StrPrinter):
    """sympy's `str()`, byte for byte, with each numeric factor's complex value (what sympy
    orders a sum's terms by: sin(pi/9), a root) and each factor's precedence (a Mul's builds
    its negative) found once per printer, not per term and twice per parenthesis."""

    def __init__(self) -> None:
        super().__init__()
        self._values: dict[sympy.Basic, complex | None] = {}
        self._precedences: dict[sympy.Basic, int] = {}
        self._parts: dict[int, tuple[Any, str]] = {}

    def _print(self, expr: Any, **kwargs: Any) -> str:
        """A part met again (the same radius in every row of a pair) printed once: by
        identity, only inside another expression (a Float prints shorter there)."""
        if kwargs or not _SHORTCUTS or not self._print_level or not getattr(expr, "args", None):
            return super()._print(expr, **kwargs)
        hit = self._parts.get(id(expr))
        if hit is None or hit[0] is not expr:
            hit = self._parts[id(expr)] = (expr, super()._print(expr))
        return hit[1]

    def _precedence(self, item: Any) -> int:
        try:
            found = self._precedences.get(item)
        except TypeError:   # an unhashable argument (a mutable matrix)
            return int(precedence(item))
        if found is None:
            found = self._precedences[item] = precedence(item)
        return found

    def parenthesize(self, item: Any, level: Any, strict: bool = False) -> str:
        """StrPrinter.parenthesize with the precedence looked up once."""
        rank = self._precedence(item)
        if rank < level or (not strict and rank <= level):
            return "(%s)" % self._print(item)
        return self._print(item)

    def _complex(self, number: sympy.Basic) -> complex | None:
        """complex(number), or None where sympy cannot take it (it stays a generator)."""
        if number not in self._values:
            try:
                self._values[number] = complex(number)
            except (TypeError, ValueError):
                self._values[number] = None
        return self._values[number]

    def _as_ordered_terms(self, expr: Any, order: Any = None) -> list[Any]:
        if order or self.order or not expr.is_Add or not _SHORTCUTS:
            return super()._as_ordered_terms(expr, order)
        return self._ordered_terms(expr)

    def _ordered_terms(self, expr: Any) -> list[Any]:
        """`Expr.as_ordered_terms()` (sympy 1.14, default order) with `_complex` for its
        `complex()` calls; a sum with an O() or a noncommutative factor goes to sympy."""
        from sympy.core.exprtools import decompose_power
        from sympy.core.numbers import Number, NumberSymbol

        def special(x: Any) -> bool:
            return not isinstance(x, (Number, NumberSymbol))

        add_args = sorted(sympy.Add.make_args(expr), key=special)
        if len(add_args) == 2 and isinstance(add_args[0], (Number, NumberSymbol)) \
                and isinstance(add_args[1], sympy.Mul):
            mul_args = sorted(sympy.Mul.make_args(add_args[1]), key=special)
            if len(mul_args) == 2 and isinstance(mul_args[0], Number) \
                    and add_args[0].is_positive and mul_args[0].is_negative:
                return add_args
        gens: set[Any] = set()
        terms = []
        for term in sympy.Add.make_args(expr):
            if term.is_Order or not term.is_commutative:
                return list(expr.as_ordered_terms())
            coeff, rest = term.as_coeff_Mul()
            total = self._complex(coeff)
            if total is None:
                return list(expr.as_ordered_terms())   # sympy raises what it raises
            powers: dict[Any, Any] = {}
            if rest is not sympy.S.One:
                for factor in sympy.Mul.make_args(rest):
                    if factor.is_number:
                        found = self._complex(factor)
                        if found is not None:
                            total *= found
                            continue
                    if not factor.is_commutative:
                        return list(expr.as_ordered_terms())
                    base, exp = decompose_power(factor)
                    powers[base] = exp
                    gens.add(base)
            terms.append((term, ((total.real, total.imag), powers)))
        ordered_gens = sorted(gens, key=sympy.default_sort_key)
        index = {g: i for i, g in enumerate(ordered_gens)}
        keyed = []
        for term, (coeff, powers) in terms:
            monom = [0] * len(ordered_gens)
            for base, exp in powers.items():
                monom[index[base]] = exp
            keyed.append((term, (coeff, tuple(monom), ())))
        key, reverse = expr._parse_order(None)
        return [term for term, _ in sorted(keyed, key=key, reverse=reverse)]


_SHARED: ContextVar[TextPrinter | None] = ContextVar("_SHARED", default=None)
"""The printer of the report being made (`one_printer`), its memos kept for that report."""


def plain_text(expr: Any) -> str:
    """`sympy.sstr(expr)`, by the report's printer while one is made."""
    printer = _SHARED.get()
    return (TextPrinter() if printer is None else printer).doprint(expr)


@contextmanager
def one_printer() -> Iterator[None]:
    """One TextPrinter for a whole report (inside another, the outer one stays)."""
    if _SHARED.get() is not None:
        yield
        return
    token = _SHARED.set(TextPrinter())
    try:
        yield
    finally:
        _SHARED.reset(token)


def text_math(expr: sympy.Basic) -> str:
    """sympy `str()` form, with relations written `a = b` (not `Eq(a, b)`)."""
    if isinstance(expr, sympy.core.relational.Relational):
        op = _RELATION_TEXT.get(expr.rel_op, expr.rel_op)
        return f"{plain_text(expr.lhs)} {op} {plain_text(expr.rhs)}"
    return plain_text(expr)


def latex_names(symbols: SymbolNames, expr: sympy.Basic | None = None) -> dict[sympy.Symbol, str]:
    """`symbol_names` for sympy.latex: omega_{\\mathrm{front.sun}}. Matched by name, so a
    tooth count `N_gs__ring` made `positive=True` by the constraints room is found too."""
    by_name: dict[str, str] = {}
    for symbol, (base, sub) in symbols.items():
        sub_tex = sub.replace("\\", "").replace("_", r"\_").replace("{", "").replace("}", "")
        by_name[symbol.name] = f"{_LATEX_BASE.get(base, base)}_{{\\mathrm{{{sub_tex}}}}}"
    keys: Iterable[object] = symbols if expr is None else getattr(expr, "free_symbols", set())
    return {s: by_name[s.name] for s in keys if isinstance(s, sympy.Symbol) and s.name in by_name}


def latex_math(expr: sympy.Basic, symbols: SymbolNames = {}) -> str:
    """LaTeX of a relation or value, with the report's symbol names."""
    return sympy.latex(expr, symbol_names=latex_names(symbols, expr))


def latex_pieces(expr: sympy.Basic, symbols: SymbolNames = {}) -> list[str]:
    """A relation or sum cut at its top-level `=` and `+`/`-` into LaTeX pieces in sympy's
    printing order, so a long relation can be set on several lines (multline)."""
    from sympy.printing.latex import LatexPrinter

    expr = as_expr(expr)
    names = latex_names(symbols, expr)
    printer = LatexPrinter({"symbol_names": names})
    sides: list[tuple[str, sympy.Basic]] = [("", expr)]
    if isinstance(expr, sympy.core.relational.Relational):
        sign = sympy.latex(expr.func(sympy.Symbol("a"), sympy.Symbol("b"), evaluate=False))
        sides = [("", expr.lhs), (sign[1:-1].strip() + " ", expr.rhs)]
    pieces: list[str] = []
    for lead, side in sides:   # the relation sign opens its right-hand side's first piece
        terms = printer._as_ordered_terms(side) if isinstance(side, sympy.Add) else [side]
        for index, term in enumerate(terms):
            if index and term.could_extract_minus_sign():
                pieces.append("- " + _latex_term(-term, names))
            elif index:
                pieces.append("+ " + _latex_term(term, names))
            else:
                pieces.append(lead + _latex_term(term, names))
    return pieces


def _latex_term(term: sympy.Basic, names: dict[sympy.Symbol, str]) -> str:
    text = sympy.latex(term, symbol_names=names)
    return rf"\left({text}\right)" if isinstance(term, sympy.Add) else text


def latex_width(tex: str) -> int:
    """A rough count of the characters LaTeX math sets (commands and braces left out; a
    fraction counts both its parts), to decide line breaks and column widths."""
    tex = re.sub(r"\\(left|right|mathrm|displaystyle|operatorname|text|,|;|!)", "", tex)
    tex = re.sub(r"\\[A-Za-z]+", "x", tex)
    return len(re.sub(r"[{}^_\s$]", "", tex))


class _Presentation(MathMLPresentationPrinter):
    """Presentation MathML whose speed symbols keep the whole body name as subscript."""

    def __init__(self, names: Mapping[str, tuple[str, str]]):
        super().__init__()
        self._gear_names = dict(names)

    def _split_super_sub(self, name: str):
        if name in self._gear_names:
            base, sub = self._gear_names[name]
            return base, [], [sub]
        return super()._split_super_sub(name)


_ENTITY = re.compile(r"&([A-Za-z][A-Za-z0-9]*);")


def _numeric_entities(markup: str) -> str:
    """Named entities (`&InvisibleTimes;`) as numeric references, so the page is XML."""

    def swap(match: re.Match[str]) -> str:
        name = match.group(1)
        if name in ("amp", "lt", "gt", "quot", "apos"):
            return match.group(0)
        char = html.entities.html5.get(name + ";")
        if char is None:
            return match.group(0)
        return "".join(f"&#x{ord(c):X};" for c in char)

    return _ENTITY.sub(swap, markup)


_MINUS = (("<mo>-</mo>", "<mo>&#x2212;</mo>"), ("<mn>-", "<mo>&#x2212;</mo><mn>"))
"""sympy writes the hyphen-minus; a reader expects the minus sign U+2212."""


def _printer(symbols: SymbolNames) -> _Presentation:
    return _Presentation({s.name: (("ω" if b == "omega" else b), sub)
                          for s, (b, sub) in symbols.items()})


def _markup(printer: _Presentation, expr: sympy.Basic) -> str:
    inner = _numeric_entities(printer.doprint(expr))
    for ascii_minus, minus in _MINUS:
        inner = inner.replace(ascii_minus, minus)
    return inner


def _math(inner: str, display: bool) -> str:
    mode = "block" if display else "inline"
    return f'<math xmlns="http://www.w3.org/1998/Math/MathML" display="{mode}">{inner}</math>'


def mathml_math(expr: sympy.Basic, symbols: SymbolNames = {}, display: bool = True) -> str:
    """A complete `<math>` element (presentation MathML) for the HTML page."""
    return _math(_markup(_printer(symbols), as_expr(expr)), display)


def mathml_pieces(expr: sympy.Basic, symbols: SymbolNames = {}) -> list[str]:
    """A relation or sum cut at its top-level `=` and `+`/`−` into `<math>` pieces, in
    the order `mathml_math` prints them, so the page can wrap a long one between terms
    (MathML Core has no line breaking: one long `<math>` would overflow or be clipped)."""
    printer = _printer(symbols)
    expr = as_expr(expr)
    sides: list[tuple[str, sympy.Basic]] = [("", expr)]
    if isinstance(expr, sympy.core.relational.Relational):
        sign = html.escape(printer.mathml_tag(expr))
        sides = [("", expr.lhs), (f'<mo form="infix">{sign}</mo>', expr.rhs)]
    pieces: list[str] = []
    for lead, side in sides:   # the relation sign opens its right-hand side's first piece
        terms = printer._as_ordered_terms(side) if isinstance(side, sympy.Add) else [side]
        for index, term in enumerate(terms):
            if index and term.could_extract_minus_sign():
                pieces.append('<mo form="infix">&#x2212;</mo>' + _markup(printer, -term))
            elif index:
                pieces.append('<mo form="infix">+</mo>' + _markup(printer, term))
            else:
                pieces.append(lead + _markup(printer, term))
    return [_math(f"<mrow>{p}</mrow>", False) for p in pieces]


_PROSE_MINUS = re.compile(r"(?:(?<=^)|(?<=[\s(\[=,:;/*+~]))-(?=[\s\d.(A-Za-zπω√∞])")


def prose_minus(text: str) -> str:
    """Prose with its minus signs as U+2212: `- ` between terms and `-3` before a number or
    symbol, not the hyphens of words (`tip-interference`) nor `--` or `->`."""
    return _PROSE_MINUS.sub("\u2212", text)


def report_path(file: str) -> str:
    """A file as a report names it: relative to the working folder, so a report handed on
    does not carry the absolute path of the machine it was made on."""
    if not os.path.isabs(file):
        return file
    try:
        return os.path.relpath(file)
    except ValueError:   # another drive (Windows): no relative path exists
        return os.path.basename(file)


def where(spans: "Iterable[Any]") -> list[str]:
    """`file:line` of each span, the file as `report_path` names it."""
    return [f"{report_path(s.file)}:{s.line}" for s in spans]


def cell_text(cell: Cell) -> str:
    """A table cell as plain text."""
    if cell is None:
        return "-"
    if isinstance(cell, Name):
        return cell.text
    if isinstance(cell, bool):
        return "yes" if cell else "no"
    if isinstance(cell, float):
        return float_text(cell)
    if isinstance(cell, (sympy.Basic, int)):
        return text_math(as_expr(cell))
    return str(cell)
