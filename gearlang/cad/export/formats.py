"""Export: STEP as a named assembly (one labelled, coloured child per body), STL, glTF;
and the mid-plane outlines of the gears as DXF or SVG (gearlang.cad.export.sections).

The output's suffix picks the format. STEP is written by our own writer
(gearlang/cad/export/step_writer.py: the B-rep walked once, entities as text, no
pcurves), or, for geometry it does not write, by OCCT on OCP directly: an XCAF document with one
component per part (parts sharing a solid, such as planets, share one product), names
and colours, transferred by STEPCAFControl (see `write_step`). STL and glTF go through
build123d.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from gearlang.atomic import write_with
from gearlang.cad.solids.assembly import Part

FORMATS = {".step": "step", ".stp": "step", ".stl": "stl", ".gltf": "gltf", ".glb": "gltf",
           ".dxf": "dxf", ".svg": "svg"}
OUTLINES = ("dxf", "svg")   # 2D: from the layout, not the solids


def to_compound(parts: list[Part], name: str):
    """A build123d assembly: each part labelled with its body name, coloured."""
    from build123d import Color, Compound, Solid
    children = []
    for part in parts:
        solid = Solid(part.shape) if part.shape.ShapeType().name == "TopAbs_SOLID" else Compound(part.shape)
        solid.label = part.name
        solid.color = Color(*part.color)
        children.append(solid)
    assembly = Compound(label=name, children=children)
    return assembly


def export(parts: list[Part], name: str, path: str | Path, layout=None, angle: float = 0.0) -> str:
    """Write `parts` to `path` (DXF and SVG: the outlines of `layout`'s gears at input angle
    `angle`); returns the format written."""
    path = Path(path)
    kind = FORMATS.get(path.suffix.lower())
    if kind is None:
        raise ValueError(f"unknown output suffix {path.suffix!r} (use .step, .stl, .gltf, .glb, .dxf or .svg)")
    if kind in OUTLINES:
        if layout is None:
            raise ValueError(f"a {kind} outline is drawn from the layout: pass `layout`")
        write_with(path, lambda temporary: write_outlines(layout, angle, name, temporary, kind))
        return kind
    if path.suffix.lower() == ".gltf":
        _text_gltf(parts, name, path)
        return kind
    # written beside the target and renamed over it once whole (gearlang.atomic): an
    # interrupted or failed export leaves the old file as it was
    write_with(path, lambda temporary: _export_to(parts, name, temporary, kind))
    return kind


def _text_gltf(parts: list[Part], name: str, path: Path) -> None:
    """A text glTF names its buffer after itself (`x.gltf` -> `x.bin`), so it is written
    under its own name in a private folder beside the target, then the buffer and the
    .gltf (last) are renamed into place: no temporary name is left inside the file."""
    from build123d import export_gltf
    with tempfile.TemporaryDirectory(prefix=f".{path.name}.", dir=path.parent) as folder:
        staged = Path(folder) / path.name
        export_gltf(to_compound(parts, name), str(staged), binary=False)
        for written in sorted(Path(folder).iterdir(), key=lambda f: f == staged):
            os.replace(written, path.parent / written.name)


def write_outlines(layout, angle: float, name: str, path: str | Path, kind: str) -> list[str]:
    """The gears' mid-plane outlines as DXF or SVG at `path`; returns the gears left out."""
    from gearlang.cad.export.sections import layout_sections
    sections, skipped = layout_sections(layout, angle)
    if kind == "dxf":
        from gearlang.cad.export.dxf_writer import write_dxf
        write_dxf(sections, name, path)
    else:
        from gearlang.cad.export.svg_writer import write_svg
        write_svg(sections, name, path)
    return skipped


def _export_to(parts: list[Part], name: str, path: Path, kind: str) -> None:
    if kind == "step":
        write_step(parts, name, path)
        return
    from build123d import export_gltf, export_stl
    assembly = to_compound(parts, name)
    if kind == "stl":
        export_stl(assembly, str(path), tolerance=0.01, angular_tolerance=0.1)
    else:
        export_gltf(assembly, str(path), binary=path.suffix.lower() == ".glb")


def write_step(parts: list[Part], name: str, path: str | Path, pcurves: bool | None = None) -> str:
    """STEP AP214 (millimetres) of `parts` as the assembly `name`; returns the writer
    used, "gearlang" or "occt".

    By default (`pcurves=None`) our writer, 2-3x faster than OCCT's, whose files OCCT
    also reads faster (shared points and curves; benchmarks/README.md "cad"); geometry it
    does not write (step_writer.Unsupported) goes to OCCT's writer with pcurves.
    `pcurves=True` / `False` asks for OCCT's writer with / without the curves on surfaces
    (`write.surfacecurve.mode`; without them OCCT's reader rebuilds them, 35-60 % slower)."""
    if pcurves is None:
        from gearlang.cad.export.step_writer import Unsupported, write_own_step
        try:
            write_own_step(parts, name, path)
            return "gearlang"
        except Unsupported:
            pcurves = True
    _occt_step(parts, name, path, pcurves)
    return "occt"


def _occt_step(parts: list[Part], name: str, path: str | Path, pcurves: bool) -> None:
    """OCCT's STEPCAFControl writer on an XCAF document: the same content build123d's
    export_step writes, without its per-node Python work."""
    from OCP.APIHeaderSection import APIHeaderSection_MakeHeader
    from OCP.IFSelect import IFSelect_ReturnStatus
    from OCP.Interface import Interface_Static
    from OCP.Message import Message, Message_Gravity
    from OCP.Quantity import Quantity_Color, Quantity_TOC_sRGB
    from OCP.STEPCAFControl import STEPCAFControl_Controller, STEPCAFControl_Writer
    from OCP.STEPControl import STEPControl_StepModelType
    from OCP.TCollection import TCollection_AsciiString, TCollection_ExtendedString, TCollection_HAsciiString
    from OCP.TDataStd import TDataStd_Name
    from OCP.TDocStd import TDocStd_Document
    from OCP.XCAFApp import XCAFApp_Application
    from OCP.TDF import TDF_Label
    from OCP.XCAFDoc import XCAFDoc_ColorType, XCAFDoc_DocumentTool, XCAFDoc_ShapeTool
    from OCP.XSControl import XSControl_WorkSession

    doc = TDocStd_Document(TCollection_ExtendedString("XmlOcaf"))
    application = XCAFApp_Application.GetApplication_s()
    application.NewDocument(TCollection_ExtendedString("MDTV-XCAF"), doc)
    application.InitDocument(doc)
    XCAFDoc_DocumentTool.SetLengthUnit_s(doc, 0.001)
    shapes = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    colours = XCAFDoc_DocumentTool.ColorTool_s(doc.Main())
    root = shapes.NewShape()
    TDataStd_Name.Set_s(root, TCollection_ExtendedString(name))
    from OCP.BRepBuilderAPI import BRepBuilderAPI_Copy
    products: list[tuple[object, str]] = []   # (shape, body): XCAF shares a product per TShape
    for part in parts:
        shape = part.shape
        if any(shape.IsPartner(s) and body != part.body for s, body in products):
            shape = BRepBuilderAPI_Copy(shape).Shape()   # another body's solid: its own product
        products.append((shape, part.body))
        component = shapes.AddComponent(root, shape, False)
        referred = TDF_Label()
        XCAFDoc_ShapeTool.GetReferredShape_s(component, referred)
        colour = Quantity_Color(*part.color, Quantity_TOC_sRGB)   # as build123d writes them
        # the instance by its own name, the product (shared by a body's copies) by the body's
        for label, label_name in ((component, part.name), (referred, part.body)):
            TDataStd_Name.Set_s(label, TCollection_ExtendedString(label_name))
            colours.SetColor(label, colour, XCAFDoc_ColorType.XCAFDoc_ColorGen)
    shapes.UpdateAssemblies()
    for printer in Message.DefaultMessenger_s().Printers():
        printer.SetTraceLevel(Message_Gravity.Message_Fail)
    STEPCAFControl_Controller.Init_s()
    previous = Interface_Static.IVal_s("write.surfacecurve.mode")
    Interface_Static.SetIVal_s("write.surfacecurve.mode", int(pcurves))
    try:
        writer = STEPCAFControl_Writer(XSControl_WorkSession(), False)
        writer.SetColorMode(True)
        writer.SetNameMode(True)
        writer.SetLayerMode(False)
        model = writer.ChangeWriter().Model()
        header = APIHeaderSection_MakeHeader(model)
        if not header.IsDone():   # OCCT 7.9 starts without a header: make one
            header = APIHeaderSection_MakeHeader(0)
            header.Apply(model)
        header.SetName(TCollection_HAsciiString(TCollection_AsciiString(name)))
        header.SetOriginatingSystem(TCollection_HAsciiString(TCollection_AsciiString("gearlang")))
        if not writer.Transfer(doc, STEPControl_StepModelType.STEPControl_AsIs):
            raise RuntimeError("STEP transfer failed")
        if writer.Write(str(path)) != IFSelect_ReturnStatus.IFSelect_RetDone:
            raise RuntimeError(f"could not write {path}")
    finally:
        Interface_Static.SetIVal_s("write.surfacecurve.mode", previous)
