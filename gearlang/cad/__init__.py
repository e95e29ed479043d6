"""gearlang.cad: true involute solids, meshed assemblies, export and codegen.

Imported only by the `cad` and `codegen` commands (build123d takes seconds to import);
`gearlang.cad.build(model)` is the notebook entry point. The rooms, in the order a build
runs through them (each imports only from rooms above it):

- spec.py: GearSpec, one gear's tooth data in mm and rad; arguments.py: `--at` angles;
- profiles/: tooth outlines as numbers (involute, fillets, B-spline fits, racks,
  noncircular and strain-wave outlines);
- layout/: where every body goes (specs, pair figures, axes, planets, bevel, noncircular
  and harmonic layouts, phases, speed ratios); `layout.build.prepare` is the entry;
- solids/: the OCP solids and the assembly (`solids.assembly.build_parts`);
- checks/: what refuses a build before any geometry, and `--check` after it;
- export/: STEP, STL, glTF; codegen.py: the standalone build123d script;
the `gearlang cad` and `gearlang codegen` command lines are gearlang.commands.cad.
"""

from __future__ import annotations

from typing import Any


def build(model: Any, train: str | None = None, at: float = 0.0, show: bool = True) -> Any:
    """Build the assembly of `model` (a path, spec text or Model) posed at input angle
    `at` (rad); returns a build123d Compound and shows it in ocp_vscode when installed."""
    from gearlang.cad.checks.refusals import analysis_errors, layout_diagnostics
    from gearlang.cad.export.formats import to_compound
    from gearlang.cad.layout.build import prepare
    from gearlang.cad.layout.mapping import cad_diagnostics
    from gearlang.cad.solids.assembly import build_parts
    from gearlang.diagnostics import GearlangError
    from gearlang.model import Model

    if not isinstance(model, Model):
        from gearlang.frontend import load
        model = load(model)
    chosen = model.train(train)
    problems = [d for d in cad_diagnostics(chosen) if d.severity.value == "error"] or \
        analysis_errors(model, chosen)   # what `gearlang cad` refuses, refused here too
    if problems:
        raise GearlangError(problems)
    layout = prepare(model, chosen)
    refused = [d for d in layout_diagnostics(layout, at) if d.severity.value == "error"]
    if refused:
        raise GearlangError(refused)
    assembly = to_compound(build_parts(layout, at), chosen.name)
    if show:
        try:
            from ocp_vscode import show as _show
            _show(assembly)
        except Exception:  # no viewer installed or running: the compound is still returned
            pass
    return assembly


__all__ = ["build"]
