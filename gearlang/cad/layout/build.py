"""Where every body goes, step by step: `build_layout` turns a train into GearSpecs, pair
figures, face planes, axes and tooth phases (gearlang.cad.layout.pairs, axes, phases),
with the noncircular and harmonic hooks; the bodies are turned about the common cone apex
where bevel meshes place them (gearlang.cad.layout.bevel). `prepare` adds every body's
speed ratio (gearlang.cad.layout.speeds): the layout the CAD commands build. No OCP
import here.
"""

from __future__ import annotations

from gearlang.cad.layout.axes import place_axes, place_faces, rack_planes, stack_groups
from gearlang.cad.layout.bevel import bevel_cones, bevel_face_widths, bevel_ratios, heel_notes
from gearlang.cad.layout.harmonic import strain_waves
from gearlang.cad.layout.mapping import gear_spec
from gearlang.cad.layout.noncircular import (equivalent_spec, noncircular_figures, noncircular_gears,
                                             noncircular_ratios, place_noncircular)
from gearlang.cad.layout.pairs import (analysis_pair_figures, gear_allowances, ring_tip_relief,
                                       standard_pair_figures)
from gearlang.cad.layout.phases import place_phases
from gearlang.cad.layout.placement import Layout, Placement
from gearlang.cad.layout.speeds import choose_input, pose_state, ratios_from_analysis, willis_ratios
from gearlang.cad.layout.worm import worm_layout
from gearlang.diagnostics import GearlangError
from gearlang.model import BodyKind, MeshKind, Model, Train


def build_layout(train: Train, analysis: object = None) -> Layout:
    """Specs, pair figures, axis positions, faces and phases of `train` at angle 0."""
    noncircular = noncircular_gears(train)
    specs = {name: equivalent_spec(noncircular[name]) if name in noncircular
             else gear_spec(train, gear) for name, gear in train.gears.items()}
    worms = worm_layout(train, specs)   # the ZI worm and its wheel (gearlang.cad.layout.worm)
    pairs = (analysis_pair_figures(train, analysis, specs) if analysis is not None
             else standard_pair_figures(train, specs))
    pairs = noncircular_figures(noncircular, pairs)
    for gear, share in gear_allowances(train, pairs, specs).items():
        specs[gear] = specs[gear].with_(thickness_allowance=share)
    for pair in pairs:   # a worm pair's backlash is all the wheel's (gearlang.cad.layout.worm)
        if pair.kind is MeshKind.WORM:
            worm, wheel = (pair.a, pair.b) if pair.a in worms else (pair.b, pair.a)
            specs[worm] = specs[worm].with_(thickness_allowance=0.0)
            specs[wheel] = specs[wheel].with_(thickness_allowance=pair.backlash)
    for pair in pairs:   # the tips the analysis reports, so the teeth keep their clearance
        if pair.tip_shortening > 0 and pair.kind is MeshKind.EXTERNAL:
            for gear in (pair.a, pair.b):
                k = max(specs[gear].tip_shortening, pair.tip_shortening)
                specs[gear] = specs[gear].with_(tip_shortening=k)
    relieved = ring_tip_relief(specs, pairs)
    layout = Layout(train, specs, pairs, _instances(train), None, analysis=analysis,
                    noncircular=noncircular)
    layout.notes.extend(relieved)
    layout.worms = worms
    layout.cones = bevel_cones(train, specs)
    specs.update(bevel_face_widths(train, specs, layout.cones))
    layout.notes.extend(heel_notes(specs, layout.cones))
    place_faces(layout)
    rack_planes(layout)   # a pinion's third and later racks on planes of their own
    place_axes(layout)
    stack_groups(layout)
    place_phases(layout)
    place_noncircular(layout)
    strain_waves(layout)   # wave-generator meshes: coaxial, the flexspline deformed
    return layout


def _instances(train: Train) -> dict[str, Placement]:
    """A Placement per body instance (a body with `count = n` gives `name[1]`..`name[n]`)."""
    out: dict[str, Placement] = {}
    for body in train.bodies.values():
        if body.kind is BodyKind.GROUND:
            continue
        count = int(train.bind(body.count)) if not train.bind(body.count).free_symbols else 1
        names = [body.name] if count == 1 else [f"{body.name}[{k + 1}]" for k in range(count)]
        for name in names:
            out[name] = Placement(name, body.name, body.kind, list(body.gears))
    return out


def prepare(model: Model, train: Train, state: str | None = None) -> Layout:
    """Layout with the analysis' centre distances and every body's speed ratio (a
    multi-speed train posed in `state`, by default its first)."""
    analysis = None
    failed = None
    try:
        from gearlang.analysis.api import analyze_model
        analysis = analyze_model(model).train(train.name)
    except GearlangError as exc:  # the user's error, reported by the analysis; CAD goes on without it
        analysis, failed = None, exc
    layout = build_layout(train, analysis)
    if failed is not None:
        layout.notes.append(f"the analysis failed ({type(failed).__name__}): standard centre "
                            f"distances and the CAD room's own speed ratios are used")
    state = pose_state(train, state)
    ratios = ratios_from_analysis(train, analysis, state) if analysis is not None else None
    if state is not None and ratios is not None:
        layout.notes.append(f"posed in state `{state}` (`--state NAME` chooses another)")
    if ratios is None and layout.noncircular:
        ratios = noncircular_ratios(layout)   # mean ratios; the pose follows Placement.turn
    if ratios is None:
        ratios = willis_ratios(train)
        layout.notes.append("speed ratios from the CAD room's own Willis solve")
    for name, placement in layout.bodies.items():
        placement.ratio = ratios.get(name, ratios.get(placement.body, 0.0))
    bevel_ratios(layout)   # a bevel-placed body spins about its own axis (rolling at the pitch cones)
    layout.input = choose_input(train)[0]
    return layout
