"""Coefficients of the elimination as a small exact algebra, with zero tests by probing.

The Willis closure (closure.py) multiplies local ratios stage after stage (Eq. 1.17, 1.23).
Building each compound coefficient in sympy costs O(n) per step at stage n (sympy sorts a
Mul's factors), so n stages would cost O(n^2). Here a coefficient is an atom: a number
(int or Fraction), a param, a `Linear` (c0 + sum c_i N_i, a row's `-(N_s + N_p)`), another
coefficient of a row as sympy wrote it (a pitch radius, a g(v)), or a `Coef` node, a
product c * prod(f_i ** e_i) or a sum of atoms that refers to earlier atoms without
copying them. Every node carries its value modulo a large prime at random values of the
params (Schwartz-Zippel), so zero tests cost no sympy; `resolve` builds sympy once, at
the end: a chain of products becomes one flat product, a sum of multiples of params one
Linear, any other sum its terms' common factors times the sum of the rest.
"""

from __future__ import annotations

import heapq
import random
from fractions import Fraction
from functools import lru_cache
from typing import TYPE_CHECKING, TypeGuard, Union, overload

import sympy
from sympy.core.basic import ordering_of_classes

if TYPE_CHECKING:   # an import, not a variable: a type to mypy even where sympy is untyped
    from sympy import Expr
else:
    Expr = sympy.Expr

PRIME = 2**61 - 1   # probes are evaluated modulo this prime (Schwartz-Zippel over GF(p))
SMALL = 4           # a product of at most this many leaves is inlined into a product of it


class Coef:
    """A compound coefficient: `coeff * prod(f ** e for f, e in factors)`, or, when `terms`
    is not None, the sum of `terms`. Hashed by identity: each node is made once."""

    __slots__ = ("index", "coeff", "factors", "terms", "probe", "leafy")

    def __init__(self, index: int, coeff: Fraction | int, factors: Factors, terms: tuple[Atom, ...] | None,
                 probe: int | None):
        self.index, self.coeff, self.factors, self.terms, self.probe = (
            index, coeff, factors, terms, probe)
        leafy = terms is None and len(factors) <= SMALL
        if leafy:
            for f, _ in factors:
                if type(f) is Coef:
                    leafy = False
                    break
        self.leafy = leafy
        """A small product of leaves only: opened by the products made of it."""

    def __repr__(self) -> str:
        return f"_k{self.index}"


class Linear:
    """c0 + sum(c_i * N_i): params with rational coefficients, outside sympy until printed.

    A row's coefficient -(N_s + N_p) and the sums of such the elimination makes (N_s + N_r
    for a held ring) stay dicts of Fractions; `expr` builds sympy's canonical Add once.
    Equal by content, so that equal sums meet in a factor table."""

    __slots__ = ("terms", "constant", "_key", "_hash", "_expr")

    def __init__(self, terms: dict[Expr, Fraction | int], constant: Fraction | int = 0):
        self.terms, self.constant = terms, constant
        self._key = (frozenset(terms.items()), constant)
        self._hash = hash(self._key)
        self._expr: Expr | None = None

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Linear) and self._key == other._key

    def __hash__(self) -> int:
        return self._hash

    def __repr__(self) -> str:
        return str(self.expr)

    @property
    def expr(self) -> Expr:
        if self._expr is None:
            self._expr = sympy.Add(*[_sympy_number(c) * x for x, c in self.terms.items()],
                                   _sympy_number(self.constant))
        return self._expr


def linear(pairs: list[tuple[Fraction | int, object]]) -> Atom | None:
    """sum(q * x) over numbers, symbols and Linears, as the simplest atom: a number, a
    symbol (coefficient 1, no constant) or a Linear; None if some x is none of these."""
    terms: dict[Expr, Fraction | int] = {}
    constant: Fraction | int = 0
    for q, x in pairs:
        if isinstance(x, (int, Fraction)):
            constant += q * x
        elif isinstance(x, Linear):
            constant += q * x.constant
            for sym, c in x.terms.items():
                terms[sym] = terms.get(sym, 0) + q * c
        elif isinstance(x, sympy.Symbol):
            terms[x] = terms.get(x, 0) + q
        elif isinstance(x, sympy.Basic) and x.is_Rational:
            constant += q * _rational(x)
        else:
            return None
    terms = {sym: c for sym, c in terms.items() if c != 0}
    if not terms:
        return constant
    if constant == 0 and len(terms) == 1:
        (sym, c), = terms.items()
        if c == 1:
            return sym
    return Linear(terms, constant)


def as_sympy(x: object) -> Expr:
    """An atom that is not a node as sympy: numbers, Linears, sympy itself."""
    if isinstance(x, (int, Fraction)):
        return _sympy_number(x)
    if isinstance(x, Linear):
        return x.expr
    return x


Atom = Union[int, Fraction, Expr, Linear, Coef]
Factors = tuple[tuple[Atom, int], ...]   # a product's (factor, exponent) pairs, no numbers
Table = dict  # base (sympy) -> integer exponent


def is_number(x: Atom) -> TypeGuard[int | Fraction]:
    """An int or a Fraction (by type: an isinstance against Fraction's ABC costs more)."""
    return type(x) is int or type(x) is Fraction


def to_atom(expr: Expr) -> Atom:
    """A row's sympy coefficient as an atom: rationals become Fractions, the rest stays."""
    if isinstance(expr, (int, Fraction)):
        return expr
    if expr.is_Rational:
        return _rational(expr)
    return expr


def _rational(expr: Expr) -> int | Fraction:
    """A sympy Rational as an int or a Fraction."""
    return int(expr.p) if expr.q == 1 else Fraction(int(expr.p), int(expr.q))


def _sympy_number(q: Fraction | int) -> Expr:
    if isinstance(q, int):
        return sympy.Integer(q)
    return sympy.Rational(q.numerator, q.denominator)


class Arena:
    """Builds coefficient nodes, decides zero by probing and rebuilds sympy at the end.

    A probe that is not a rational function of the params (a noncircular g(v)) is None;
    zero tests then fall back to `simplify` of the resolved expression.
    """

    def __init__(self, seed: int = 20261213):
        self.count = 0
        self._leaf_probe: dict[Expr | Linear, int | None] = {}
        self._inverse: dict[int, int] = {}                  # probe -> its inverse mod PRIME
        self._random = random.Random(seed)
        self._sum_expr: dict[Coef, Expr | Linear] = {}       # a sum below a product, resolved
        self._ready: set[Coef] = set()                       # every sum below it resolved
        self._resolved: dict[tuple[Coef, Expr | None], Expr | Linear] = {}

    def fork(self) -> Arena:
        """An arena in this one's state (probes, generator, what is resolved), to go on alone:
        a remembered elimination's (solutions.py), as a new elimination would leave it."""
        other = Arena()
        other.count, other._leaf_probe, other._inverse = self.count, dict(self._leaf_probe), dict(self._inverse)
        other._random.setstate(self._random.getstate())
        other._sum_expr, other._ready, other._resolved = dict(self._sum_expr), set(self._ready), dict(self._resolved)
        return other

    # ------------------------------------------------------------ probes
    @overload
    def value(self, x: int | Fraction) -> int: ...
    @overload
    def value(self, x: Atom) -> int | None: ...

    def value(self, x: Atom) -> int | None:
        """The atom at the probe point, modulo PRIME; None when it is not a rational function."""
        if type(x) is Coef:
            return x.probe
        if type(x) is int:
            return x % PRIME
        if type(x) is Fraction:
            return x.numerator * pow(x.denominator, -1, PRIME) % PRIME
        if x not in self._leaf_probe:
            if isinstance(x, Linear):
                total = self.value(x.constant)
                for sym, c in x.terms.items():
                    total = (total + self.value(c) * self._symbol_value(sym)) % PRIME
                self._leaf_probe[x] = total
            else:
                self._leaf_probe[x] = self._expr_value(x)
        return self._leaf_probe[x]

    def _expr_value(self, expr: Expr) -> int | None:
        if expr.is_Rational:
            return self.value(_rational(expr))
        if expr.is_Symbol:
            return self._symbol_value(expr)
        if expr.is_Add or expr.is_Mul:
            total = 0 if expr.is_Add else 1
            for arg in expr.args:
                v = self._expr_value(arg)
                if v is None:
                    return None
                total = (total + v) % PRIME if expr.is_Add else total * v % PRIME
            return total
        if expr.is_Pow and expr.exp.is_Integer:
            base = self._expr_value(expr.base)
            if base is None or (base == 0 and expr.exp < 0):
                return None
            return pow(base, int(expr.exp), PRIME)
        return None

    def _symbol_value(self, sym: Expr) -> int:
        """A param's random value, drawn on first use."""
        v = self._leaf_probe.get(sym)
        if v is None:
            v = self._leaf_probe[sym] = 2 + self._random.getrandbits(60)   # in [2, PRIME - 1)
        return v

    def is_zero(self, x: Atom) -> bool:
        if is_number(x):
            return x == 0
        v = self.value(x)
        if v is not None:
            return v == 0
        return sympy.simplify(self.resolve(x)) == 0

    def same(self, a: Atom, b: Atom) -> bool:
        """Whether two atoms are equal (by their probes, else by `simplify`)."""
        if is_number(a) and is_number(b):
            return a == b
        va, vb = self.value(a), self.value(b)
        if va is not None and vb is not None:
            return va == vb
        return sympy.simplify(self.resolve(a) - self.resolve(b)) == 0

    # ------------------------------------------------------------ arithmetic
    def _node(self, coeff: Fraction | int, factors: Factors, terms: tuple[Atom, ...] | None,
              probe: int | None) -> Coef:
        node = Coef(self.count, coeff, factors, terms, probe)
        self.count += 1
        return node

    def _product(self, coeff: Fraction | int, factors: Factors, probe: int | None) -> Atom:
        """coeff * prod(f ** e) as an atom: a number, a lone factor, or a product node;
        `probe` is its value, which the caller has from its operands' probes."""
        if not factors:
            return coeff
        if coeff == 1 and len(factors) == 1 and factors[0][1] == 1:
            return factors[0][0]
        return self._node(coeff, factors, None, probe)

    def _inverse_value(self, v: int | None) -> int | None:
        if v is None or v == 0:
            return None
        if v not in self._inverse:
            self._inverse[v] = pow(v, -1, PRIME)
        return self._inverse[v]

    def scale(self, q: Fraction | int, x: Atom) -> Atom:
        """q * x, sharing x's factors."""
        if is_number(x):
            return q * x
        if q == 0:
            return 0
        if q == 1:
            return x
        v = self.value(x)
        probe = None if v is None else self.value(q) * v % PRIME
        if type(x) is Coef and x.terms is None:
            return self._node(q * x.coeff, x.factors, None, probe)
        return self._node(q, ((x, 1),), None, probe)

    def mul(self, a: Atom, b: Atom) -> Atom:
        if is_number(a):
            return self.scale(a, b)
        if is_number(b):
            return self.scale(b, a)
        va, vb = self.value(a), self.value(b)
        probe = None if va is None or vb is None else va * vb % PRIME
        a_open = a if type(a) is Coef and a.leafy else None
        b_open = b if type(b) is Coef and b.leafy else None
        if a_open is not None or b_open is not None:   # a small product of leaves is opened, so that N/N cancels
            table: dict[Atom, int] = {}
            for f, e in ((a_open.factors if a_open is not None else ((a, 1),))
                         + (b_open.factors if b_open is not None else ((b, 1),))):
                table[f] = table.get(f, 0) + e
            coeff = (a_open.coeff if a_open is not None else 1) * (b_open.coeff if b_open is not None else 1)
            return self._product(coeff, tuple((f, e) for f, e in table.items() if e != 0), probe)
        if a is b:
            return self._node(1, ((a, 2),), None, probe)
        return self._node(1, ((a, 1), (b, 1)), None, probe)

    def inverse(self, x: Atom) -> Atom:
        if is_number(x):
            return x if x in (1, -1) else Fraction(1) / x
        probe = self._inverse_value(self.value(x))
        if type(x) is Coef and x.leafy:
            c = x.coeff
            return self._product(c if c in (1, -1) else Fraction(1) / c,
                                 tuple((f, -e) for f, e in x.factors), probe)
        return self._node(1, ((x, -1),), None, probe)

    def add(self, parts: list[Atom]) -> Atom:
        """The sum of atoms; 0 when it vanishes (by the probe, else by `simplify`)."""
        constant: Fraction | int = 0
        others: list[Atom] = []
        for x in parts:
            if is_number(x):
                constant += x
            else:
                others.append(x)
        if not others:
            return constant
        if constant == 0 and len(others) == 1:
            return others[0]
        terms = tuple(others) + ((constant,) if constant != 0 else ())
        probe: int | None = None
        total = 0
        for x in terms:
            v = self.value(x)
            if v is None:
                break
            total = (total + v) % PRIME
        else:
            probe = total
        node = self._node(1, (), terms, probe)
        if probe == 0 or (probe is None and sympy.simplify(self.resolve(node)) == 0):
            return 0
        return node

    # ------------------------------------------------------------ back to sympy
    def resolve(self, x: Atom, times: Expr | None = None) -> Expr:
        """The atom as a sympy expression (times `times`, built into the same product).

        A product reuses what an earlier call built for a product below it (the speed of
        the set before, say), so that one flat sympy product is made per call."""
        if not isinstance(x, Coef):
            expr = as_sympy(x)
            return expr if times is None else expr * times
        key = (x, times)
        if key not in self._resolved:
            self._prepare(x)
            if x.terms is None:
                coeff, table = self._table(x, times)
                self._resolved[key] = _build(coeff, table)
            else:
                self._resolved[key] = self._sum(x, times)
        return as_sympy(self._resolved[key])

    def _prepare(self, x: Coef) -> None:
        """Resolve every sum below x, oldest first, so that no recursion runs deep."""
        if x in self._ready:
            return
        seen, stack, sums = {x}, [x], []
        while stack:
            node = stack.pop()
            if node.terms is not None and node is not x and node not in self._sum_expr:
                sums.append(node)
            for child in (node.terms if node.terms is not None else (f for f, _ in node.factors)):
                if isinstance(child, Coef) and child not in seen and child not in self._ready:
                    seen.add(child)
                    stack.append(child)
        for node in sorted(sums, key=lambda n: n.index):
            self._sum_expr[node] = self._sum(node, None)
            self._resolved[(node, None)] = self._sum_expr[node]
        self._ready |= seen - {x}

    def _sum(self, s: Coef, times: Expr | None) -> Expr | Linear:
        """A sum as the product of its terms' common factors and the sum of what is left;
        a sum of multiples of params and Linears is a Linear (no sympy)."""
        assert s.terms is not None   # called for sum nodes only
        tables = [self._term_table(t, times) for t in s.terms]
        if times is None and all(len(table) <= 1 and all(e == 1 for e in table.values())
                                 for _, table in tables):
            total = linear([(c, next(iter(table), 1)) for c, table in tables])
            if total is not None:
                return total
        common: Table = {}
        if all(table for _, table in tables):
            for base, e in tables[0][1].items():
                es = [table.get(base, 0) for _, table in tables]
                if all(v > 0 for v in es):
                    common[base] = min(es)
                elif all(v < 0 for v in es):
                    common[base] = max(es)
        rest = sympy.Add(*[_build(c, {b: e - common.get(b, 0) for b, e in table.items()})
                           for c, table in tables])
        return _build(1, {**common, rest: common.get(rest, 0) + 1})

    def _term_table(self, t: Atom, times: Expr | None) -> tuple[Fraction | int, Table]:
        if isinstance(t, Coef) and t.terms is None:
            return self._table(t, times)
        coeff, table = (t, {}) if is_number(t) else (1, {self._base(t): 1})
        if times is not None:
            table[times] = 1
        return coeff, table

    def _base(self, f: Atom) -> Expr | Linear:
        return self._sum_expr[f] if isinstance(f, Coef) else f

    def _table(self, x: Coef, times: Expr | None) -> tuple[Fraction | int, Table]:
        """A product (times `times`) as (coefficient, {base: exponent}), bases free of nodes.
        The products below are walked newest first, each once with its exponent summed over
        the paths to it; one already resolved is taken whole (with `times` if it has it)."""
        coeff: Fraction | int = 1
        table: Table = {}
        weight = {x: 1}
        heap = [(-x.index, x)]
        pending = times
        while heap:
            _, node = heapq.heappop(heap)
            m = weight.pop(node)
            if m == 0:
                continue
            if node is not x:
                done = self._resolved.get((node, pending)) if m == 1 and pending is not None else None
                if done is not None:
                    table[done] = table.get(done, 0) + 1
                    pending = None
                    continue
                done = self._resolved.get((node, None))
                if done is not None:
                    table[done] = table.get(done, 0) + m
                    continue
            if node.coeff != 1:
                coeff *= _power(node.coeff, m)
            for f, e in node.factors:
                if isinstance(f, Coef) and f.terms is None:
                    if f not in weight:
                        weight[f] = 0
                        heapq.heappush(heap, (-f.index, f))
                    weight[f] += m * e
                else:
                    base = self._base(f)
                    table[base] = table.get(base, 0) + m * e
        if pending is not None:
            table[pending] = table.get(pending, 0) + 1
        return coeff, table


def _power(q: Fraction | int, m: int) -> Fraction | int:
    """q ** m exactly (an int to a negative power would be a float)."""
    if m >= 0 or isinstance(q, Fraction):
        return q ** m
    return q ** -m if q in (1, -1) else Fraction(1, q) ** -m


def _build(coeff: Fraction | int, table: Table) -> Expr:
    """One sympy product of the coefficient and the powers of the table. A long product's
    factors are handed over in sympy's own order (`_order`), so that its sort in Mul finds
    them sorted (n comparisons instead of n log n); products (a resolved speed reused)
    come last, as Mul appends their factors, already sorted."""
    args = [as_sympy(b) if e == 1 else as_sympy(b) ** e for b, e in table.items() if e != 0]
    if len(args) > 8:
        args = sorted((a for a in args if not a.is_Mul), key=_order) + [a for a in args if a.is_Mul]
    return sympy.Mul(_sympy_number(coeff), *args)


@lru_cache(maxsize=1 << 16)
def _order(expr: sympy.Basic) -> tuple:
    """A sort key that orders as sympy's Basic.compare does (class by ordering_of_classes,
    else by name; then the length and items of the hashable content). Only a hint: Mul
    sorts again, so a case where it differs costs comparisons, never correctness."""
    name = type(expr).__name__
    try:
        rank: tuple = (ordering_of_classes.index(name), "")
    except ValueError:
        rank = (len(ordering_of_classes) + 1, name)
    content = expr._hashable_content()
    if expr.is_Symbol:   # a name and assumptions: nothing to order inside
        return rank + (len(content), content)
    return rank + (len(content), tuple(_item(x) for x in content))


def _item(x: object) -> object:
    if isinstance(x, sympy.Basic):
        return _order(x)
    if isinstance(x, frozenset):
        return _order(sympy.Basic(*x))
    return x
