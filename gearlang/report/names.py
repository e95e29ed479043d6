"""Quantity symbols as a reader expects them: the geometry rooms spell them in ASCII
(`alpha_wt`, `eps_a`, `r_b,gs.sun`); the typeset reports show α_wt, ε_α, r_b,gs.sun.

A `Name` is a table cell holding such a spelling; the text report and the JSON keep the
ASCII, HTML shows Greek letters with an HTML subscript, LaTeX and Markdown `\\alpha_{...}`.
"""

from __future__ import annotations

import html
import re

from gearlang.records import dataclass


GREEK = {name: (char, rf"\{name}") for name, char in (
    ("alpha", "α"), ("beta", "β"), ("gamma", "γ"), ("delta", "δ"), ("zeta", "ζ"),
    ("eta", "η"), ("theta", "θ"), ("kappa", "κ"), ("lambda", "λ"), ("mu", "μ"),
    ("nu", "ν"), ("xi", "ξ"), ("pi", "π"), ("rho", "ρ"), ("sigma", "σ"), ("tau", "τ"),
    ("phi", "φ"), ("chi", "χ"), ("psi", "ψ"), ("omega", "ω"), ("Gamma", "Γ"),
    ("Delta", "Δ"), ("Theta", "Θ"), ("Lambda", "Λ"), ("Pi", "Π"), ("Sigma", "Σ"),
    ("Phi", "Φ"), ("Psi", "Ψ"), ("Omega", "Ω"))}
GREEK["eps"] = GREEK["epsilon"] = ("ε", r"\varepsilon")
_CONTACT = {"a": "alpha", "b": "beta", "g": "gamma"}
"""ε_α, ε_β, ε_γ: transverse, overlap and total contact ratio (ISO 21771), spelt eps_a..."""

_SHAPE = re.compile(r"(?P<base>[A-Za-z]+)(?:_(?P<sub>[^\s~'()]+))?(?P<accent>~?)"
                    r"(?P<tail>'*(?:\([a-z]\))?(?: (?:min|max|nom))?)")


@dataclass(frozen=True, slots=True)
class Name:
    """A quantity's symbol as a room spells it, e.g. "alpha_wt" (see the module doc)."""

    text: str


@dataclass(frozen=True, slots=True)
class Parts:
    """A symbol taken apart: base letter(s), subscript pieces, tilde accent and what
    follows (primes, an argument, " min"); each piece is (text, is_greek)."""

    base: tuple[tuple[str, bool], ...]
    sub: tuple[tuple[str, bool], ...]
    tilde: bool
    tail: str


def _base(word: str) -> tuple[tuple[str, bool], ...]:
    if word in GREEK:
        return ((word, True),)
    if word.startswith("d") and word[1:] in GREEK:   # dkappa: a change of kappa
        return (("d", False), (word[1:], True))
    return ((word, False),)


def parts(text: str) -> Parts | None:
    """The pieces of a symbol spelling, or None when it is not one (then shown as text)."""
    match = _SHAPE.fullmatch(text)
    if match is None:
        return None
    base = match.group("base")
    sub: list[tuple[str, bool]] = []
    for piece in (match.group("sub") or "").split(",") if match.group("sub") else []:
        word = _CONTACT.get(piece, piece) if base in ("eps", "epsilon") else piece
        sub.append((word, word in GREEK))
    return Parts(_base(base), tuple(sub), bool(match.group("accent")), match.group("tail"))


def _greek_words(text: str, index: int) -> str:
    """Greek names standing alone in free text (I/2pi -> I/2π); `index` 0 Unicode, 1 LaTeX."""
    return re.sub(r"(?<![A-Za-z])(" + "|".join(sorted(GREEK, key=len, reverse=True))
                  + r")(?![A-Za-z])", lambda m: GREEK[m.group(1)][index], text)


def name_html(name: Name) -> str:
    """HTML: italic base (Greek as its letter), the subscript upright."""
    p = parts(name.text)
    if p is None:
        return html.escape(_greek_words(name.text, 0))
    base = "".join(GREEK[w][0] if g else w for w, g in p.base)
    base = base + "\u0303" if p.tilde else base   # combining tilde: j̃
    sub = ",".join(GREEK[w][0] if g else w for w, g in p.sub)
    return (f'<span class="symbol"><i>{html.escape(base)}</i>'
            + (f"<sub>{html.escape(sub)}</sub>" if sub else "") + html.escape(p.tail)
            + "</span>")


def _tex_text(text: str) -> str:
    return text.replace("\\", "").replace("_", r"\_").replace("{", "").replace("}", "") \
        .replace("#", r"\#").replace("%", r"\%").replace("&", r"\&").replace("$", r"\$") \
        .replace("~", "").replace("^", "")


def name_latex(name: Name) -> str:
    """LaTeX math (without the dollars): \\alpha_{\\mathrm{wt}}, \\varepsilon_{\\alpha}."""
    p = parts(name.text)
    if p is None:
        return rf"\text{{{_tex_text(name.text)}}}"
    base = " ".join(GREEK[w][1] if g else (w if len(w) == 1 else rf"\mathrm{{{w}}}")
                    for w, g in p.base)
    base = rf"\tilde{{{base}}}" if p.tilde else base
    sub = ",".join(GREEK[w][1] if g else rf"\mathrm{{{_tex_text(w)}}}" for w, g in p.sub)
    tail = p.tail.replace(" ", r"\,\mathrm{", 1) + "}" if " " in p.tail else p.tail
    return base + (f"_{{{sub}}}" if sub else "") + tail
