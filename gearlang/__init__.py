"""gearlang: a declarative gear-train language and its compiler.

The public facade. Heavy parts (sympy solving, build123d) load only when used:
`import gearlang` stays light and never imports build123d. The package is typed
(`py.typed`): `load`, `compile`, `analyze` and the result types below are what a
type checker sees. In a notebook the model and the results display themselves: the
renderer installed here (gearlang.display) loads gearlang.report only when asked.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable

from gearlang import display as _display
from gearlang._version import __version__

__all__ = [
    "__version__",
    "load",
    "compile",
    "analyze",
    "to_json",
    "AnalysisResult",
    "TrainAnalysis",
    "Ratio",
    "Model",
    "Compilation",
    "Session",
    "Diagnostic",
    "GearlangError",
    "InternalError",
    "KinematicsError",
]

if TYPE_CHECKING:  # pragma: no cover
    from gearlang.analysis.result import AnalysisResult, KinematicsError, Ratio, TrainAnalysis
    from gearlang.diagnostics import Diagnostic, GearlangError, InternalError
    from gearlang.frontend import Compilation
    from gearlang.model import Model
    from gearlang.session import Session


def load(path_or_text: str | Path, *, include_paths: Iterable[str | Path] = ()) -> Model:
    """Compile a file (or spec text) to a `Model`; raise `GearlangError` on errors."""
    from gearlang.frontend import load as _load

    return _load(path_or_text, include_paths=include_paths)


def compile(path_or_text: str | Path, *,  # noqa: A001 - the verb users expect
            include_paths: Iterable[str | Path] = ()) -> Compilation:
    """Compile and return a `Compilation` (model or None, plus every diagnostic)."""
    from gearlang.frontend import compile_any

    return compile_any(path_or_text, include_paths=include_paths)


def analyze(path_or_text: str | Path, *, include_paths: Iterable[str | Path] = (),
            train: str | None = None) -> AnalysisResult:
    """Compile and analyse: mobility, closure, ratios, tables, constraints, pairs.
    `train`: only that train, with its own and the file's diagnostics (the CLI's --train)."""
    from gearlang.analysis.api import analyze as _analyze

    return _analyze(path_or_text, include_paths=include_paths, train=train)


def to_json(result: AnalysisResult, file: str | None = None) -> dict[str, Any]:
    """The object `gearlang analyze --format json` prints (docs/json.md) for a result;
    `file`: the name it gives the spec (default: the model's path, as compiled)."""
    from gearlang.report.json_out import report_json

    name = file if file is not None else (result.model.path if result.model is not None else "<string>")
    return report_json(result, name)


def _notebook(obj: object, mime: str) -> str | None:
    """The report room's picture of a model or result (gearlang.report.notebook)."""
    from gearlang.report.notebook import render

    return render(obj, mime)


_display.install(_notebook)


def __getattr__(name: str) -> Any:
    """The exported types, imported on first use (sympy comes with the results)."""
    module: Any = None
    if name in ("Diagnostic", "GearlangError", "InternalError"):
        from gearlang import diagnostics as module
    elif name in ("AnalysisResult", "TrainAnalysis", "Ratio", "KinematicsError"):
        from gearlang.analysis import result as module
    elif name == "Model":
        from gearlang import model as module
    elif name == "Compilation":
        from gearlang import frontend as module
    elif name == "Session":   # the warm, content-cached compiler (editors, gearlang lsp)
        from gearlang import session as module
    if module is None:
        raise AttributeError(f"module 'gearlang' has no attribute {name!r}")
    return getattr(module, name)


def __dir__() -> list[str]:
    """The lazily loaded exports too, for tab completion in a notebook."""
    return sorted(set(globals()) | set(__all__))
