"""CC3DML -> :class:`~cpm.model.spec.ModelSpec`.

Entry points:

* :func:`load_model` (``.xml`` CC3DML file or ``.cc3d`` project),
* :func:`parse_xml_string` (XML text),
* :func:`parse_element` (an lxml element or an :class:`~cc3dml.xmlutils.ElementCC3D`,
  e.g. XML built in Python).

All problems of one model are collected and raised together as one
:class:`~cpm.model.errors.ModelErrors`; warnings go to ``ModelSpec.warnings``.  Elements
are handled by the parsers in ``cc3dml.plugins`` (looked up by name in the registry).

Order of work mirrors CompuCell3D: the CellType plugin is read first (other sections
refer to type names), then Potts and Metadata, then the plugins in XML order, then the
steppables; finally the implicit plugin dependencies are resolved.
"""
from __future__ import annotations

import os
from typing import Any, Optional, Union

from .context import ParseContext, element_children, is_element, xpath_of
from cpm.model.errors import Diagnostics, ModelError, ModelErrors, did_you_mean
from cpm.model.memory import check_model as check_memory
from .plugins import registry
from .plugins.base import PLUGIN, ROLE_INITIALIZER, STEPPABLE
from .potts import parse_metadata, parse_potts
from .project import effective_version, is_version, read_project
from cpm.model.spec import CellTypeSpec, ModelSpec, PluginSpec, ProjectSpec, PottsSpec, SteppableSpec, Source
from .xmlsafe import entity_nodes, parse_bytes

ROOT_CHILDREN = ("Metadata", "Potts", "Plugin", "Steppable", "Extensions", "SkipSchemaValidation")

__all__ = ["load_model", "parse_xml_string", "parse_element", "parse_file"]


# ---------------------------------------------------------------------------- public API
def load_model(path: Union[str, os.PathLike], cc3d_version: Optional[str] = None, *,
               xml: Any = None, base_dir: Optional[str] = None,
               allow_not_implemented: bool = False) -> ModelSpec:
    """Load a model from a ``.cc3d`` project or a ``.xml`` CC3DML file.

    ``cc3d_version`` overrides the project's ``version`` attribute (the CompuCell3D
    version whose semantics apply; None for a bare .xml means the newest).  ``xml``
    supplies the CC3DML (text, lxml element or ElementCC3D) for a project whose Python
    script builds it; when given it wins over the project's XMLScript, as in CompuCell3D.
    ``base_dir`` (bare .xml only) replaces the XML file's folder as the project folder
    that relative paths such as PIFName are resolved against.
    With ``allow_not_implemented`` a model whose only problems are not-implemented
    features is returned (those features skipped, listed in ``ModelSpec.not_implemented``).
    """
    path = os.path.abspath(os.fspath(path))
    if not os.path.exists(path):
        raise ModelErrors([ModelError(path, None, "", f"file not found: {path}")], source=path)
    if path.lower().endswith(".cc3d"):
        if base_dir is not None:
            raise TypeError("base_dir= is only used with a bare .xml file (a project's folder is its own)")
        return _load_project_model(path, cc3d_version, xml, allow_not_implemented)
    if xml is not None:
        raise TypeError("xml= is only used with a .cc3d project")
    if base_dir is not None:
        base_dir = os.path.abspath(os.fspath(base_dir))
    return parse_file(path, base_dir=base_dir, cc3d_version=cc3d_version,
                      allow_not_implemented=allow_not_implemented)


def parse_file(path: str, *, base_dir: Optional[str] = None, cc3d_version: Optional[str] = None,
               project: Optional[ProjectSpec] = None, allow_not_implemented: bool = False) -> ModelSpec:
    """Parse a CC3DML file (``base_dir`` defaults to the file's folder)."""
    path = os.path.abspath(path)
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise ModelErrors([ModelError(path, None, "", f"cannot read file: {e.strerror or e}")], source=path)
    root, errs = parse_bytes(data, path)
    if root is None:
        raise ModelErrors(errs, source=path)
    if root.tag == "Simulation" and project is None:      # a .cc3d file under another name
        return _load_project_model(path, cc3d_version, None, allow_not_implemented)
    return parse_element(root, base_dir or os.path.dirname(path), source_file=path,
                         cc3d_version=cc3d_version, project=project,
                         allow_not_implemented=allow_not_implemented)


def parse_xml_string(text: Union[str, bytes], base_dir: Optional[str] = None, source_file: Optional[str] = None,
                     *, cc3d_version: Optional[str] = None, project: Optional[ProjectSpec] = None,
                     allow_not_implemented: bool = False) -> ModelSpec:
    """Parse CC3DML text; ``base_dir`` is the project folder used for relative paths (PIFName)."""
    root, errs = parse_bytes(text, source_file)
    if root is None:
        raise ModelErrors(errs, source=source_file)
    return parse_element(root, base_dir, source_file=source_file, cc3d_version=cc3d_version,
                         project=project, allow_not_implemented=allow_not_implemented)


def parse_element(root: Any, base_dir: Optional[str] = None, source_file: Optional[str] = None, *,
                  cc3d_version: Optional[str] = None, project: Optional[ProjectSpec] = None,
                  allow_not_implemented: bool = False) -> ModelSpec:
    """Parse an lxml ``<CompuCell3D>`` element (or an ElementCC3D wrapping one)."""
    root = _as_lxml(root)
    diag = Diagnostics()
    version = effective_version(cc3d_version, project)
    if version is not None and not is_version(version):
        diag.error(None, f"cc3d_version '{version}' is not a version number like 4.8.0")
    if project is not None:
        for w in project.warnings:
            diag.add_warning(w)
    spec = _build(root, diag, source_file, base_dir, version, project)
    if spec is not None:
        check_memory(spec, diag)          # refuse a lattice the machine cannot hold, before any allocation
    diag.errors.sort(key=lambda e: (e.file != source_file, e.file or "", e.line or 0))
    if diag.errors:
        if spec is not None and allow_not_implemented and all(e.is_not_implemented for e in diag.errors):
            spec.not_implemented = list(dict.fromkeys(e.feature or e.message for e in diag.errors))
            for e in diag.errors:
                diag.warn(Source(e.file, e.line, e.xpath), e.message + " (skipped)")
            spec.warnings = list(diag.warnings)
            return spec
        diag.raise_if_errors(spec=spec, source=source_file)
    assert spec is not None
    return spec


# ---------------------------------------------------------------------------- internals
def _as_lxml(root: Any) -> Any:
    el = getattr(root, "CC3DXMLElement", None)
    if el is not None:
        return el
    if not is_element(root):
        raise TypeError(f"parse_element needs an lxml element or ElementCC3D, got {type(root).__name__}")
    return root


def _load_project_model(path: str, cc3d_version: Optional[str], xml: Any,
                        allow_not_implemented: bool) -> ModelSpec:
    diag = Diagnostics()
    project = read_project(path, diag)
    if project is None or diag.errors:
        diag.raise_if_errors(source=path)
    assert project is not None
    if xml is not None:
        # XML built by the project's Python script: errors name that script (no line: the
        # elements were made in Python)
        src = project.python_script
        if isinstance(xml, (str, bytes)):
            return parse_xml_string(xml, project.folder, src, cc3d_version=cc3d_version, project=project,
                                    allow_not_implemented=allow_not_implemented)
        return parse_element(xml, project.folder, src, cc3d_version=cc3d_version, project=project,
                             allow_not_implemented=allow_not_implemented)
    if project.xml_script is None:
        raise ModelErrors([ModelError(path, None, "/Simulation",
                                      "the project has no XMLScript, so the model XML must come from its "
                                      "Python script",
                                      "run the project through the Python API, or pass xml= to load_model")],
                          warnings=project.warnings, source=path)
    m = parse_file(project.xml_script, base_dir=project.folder, cc3d_version=cc3d_version, project=project,
                   allow_not_implemented=allow_not_implemented)
    return m


def _build(root: Any, diag: Diagnostics, source_file: Optional[str], base_dir: Optional[str],
           version: Optional[str], project: Optional[ProjectSpec]) -> Optional[ModelSpec]:
    ctx = ParseContext(diag, source_file, base_dir, version)
    if root.tag != "CompuCell3D":
        hint = None
        if root.tag == "Simulation":
            hint = "this is a .cc3d project file: load it with load_model(<file>.cc3d)"
        elif root.tag in ROOT_CHILDREN:
            hint = f"wrap <{root.tag}> in <CompuCell3D>...</CompuCell3D>"
        ctx.error(root, f"the root element must be <CompuCell3D>, found <{root.tag}>", hint)
        return None
    for n in entity_nodes(root):
        parent = n.getparent()
        diag.error(Source(source_file, n.sourceline, ctx.xpath(parent) if parent is not None else ""),
                   f"XML entity reference &{n.name}; is not expanded (entities are not supported)",
                   "write the value itself instead of an entity")

    children = element_children(root)
    skip_schema = any(c.tag == "SkipSchemaValidation" for c in children)
    hints: dict = {}                       # one close-match search per distinct tag
    for c in children:
        if c.tag not in ROOT_CHILDREN:
            if c.tag not in hints:
                hints[c.tag] = did_you_mean(c.tag, ROOT_CHILDREN[:5])
            hint = hints[c.tag]
            if skip_schema:
                ctx.warn(c, f"unknown element <{c.tag}> under <CompuCell3D> is ignored", hint)
            else:
                ctx.error(c, f"unknown element <{c.tag}> under <CompuCell3D> (CompuCell3D's schema rejects it)",
                          hint)

    potts_els = [c for c in children if c.tag == "Potts"]
    meta_els = [c for c in children if c.tag == "Metadata"]
    plugin_els = [c for c in children if c.tag == "Plugin"]
    step_els = [c for c in children if c.tag == "Steppable"]
    for group, tag in ((potts_els, "Potts"), (meta_els, "Metadata")):
        if len(group) > 1:
            ctx.warn(group[1], f"<{tag}> is given {len(group)} times; the first one (line "
                               f"{group[0].sourceline}) is used, as CompuCell3D does")

    # 1. the CellType plugin first: everything else refers to type names ---------------
    ct_els = [p for p in plugin_els if p.get("Name") == "CellType"]
    celltype_parser = registry.lookup(PLUGIN, "CellType")
    if ct_els:
        cell_types: list[CellTypeSpec] = celltype_parser.parse(ct_els[0], ctx)
    else:
        cell_types = [CellTypeSpec(id=0, name="Medium")]
        ctx.types = {"Medium": 0}

    # 2. Potts and Metadata ---------------------------------------------------------
    potts: Optional[PottsSpec] = None
    if not potts_els:
        ctx.error(root, "the model has no <Potts> section", 'add <Potts><Dimensions x="100" y="100" z="1"/>'
                                                            '<Steps>100</Steps></Potts>')
    else:
        potts = parse_potts(potts_els[0], ctx)
    if meta_els:
        parse_metadata(meta_els[0], ctx, potts)

    # 3. plugins in XML order -----------------------------------------------------------
    plugins: list[PluginSpec] = []
    parsers: dict[str, Any] = {}
    seen_names: dict[str, Any] = {}       # canonical name -> first element
    known_plugins = registry.all_known(PLUGIN)
    known_steppables = registry.all_known(STEPPABLE)
    for el in plugin_els:
        name = el.get("Name")
        if name is None:
            ctx.error(el, "<Plugin> needs the attribute Name=", 'e.g. <Plugin Name="Volume">')
            continue
        parser = registry.lookup(PLUGIN, name)
        canonical = parser.name if parser else registry.not_implemented(PLUGIN).get(name, name)
        if canonical in seen_names:
            first = seen_names[canonical]
            as_ = f" as '{first.get('Name')}'" if first.get("Name") != name else ""
            ctx.error(el, f"plugin {canonical} is declared twice (first{as_} at line {first.sourceline})",
                      "CompuCell3D requires unique plugin names: merge the two elements")
            continue
        seen_names[canonical] = el
        if parser is None:
            ni = registry.not_implemented(PLUGIN)
            if name in ni:
                ctx.not_implemented(el, ni[name],
                                    f"plugin {name} is a CompuCell3D plugin that is not implemented yet")
            elif name in registry.implemented(STEPPABLE) or name in registry.not_implemented(STEPPABLE):
                ctx.error(el, f"{name} is a steppable, not a plugin", f'write <Steppable Type="{name}">')
            else:
                ctx.error(el, f"unknown plugin '{name}'", did_you_mean(name, known_plugins, "plugins"))
            continue
        if parser.name == "CellType":
            params = None
        else:
            params = parser.parse(el, ctx)
        ctx.declared.append(parser.name)
        parsers[parser.name] = (parser, params)
        plugins.append(PluginSpec(name=parser.name, params=params, source=ctx.src(el), xml_name=name))

    # 4. steppables in XML order ----------------------------------------------------------
    initializers: list[Any] = []
    steppables: list[SteppableSpec] = []
    init_parsers: list[Any] = []
    seen_types: dict[str, Any] = {}
    for el in step_els:
        typ = el.get("Type")
        if typ is None:
            ctx.error(el, "<Steppable> needs the attribute Type=", 'e.g. <Steppable Type="PIFInitializer">')
            continue
        if typ in seen_types:
            ctx.error(el, f"steppable {typ} is declared twice (first at line {seen_types[typ].sourceline})",
                      "CompuCell3D requires unique steppable types")
            continue
        seen_types[typ] = el
        freq = 1
        if el.get("Frequency") is not None:
            f = ctx.int_attr(el, "Frequency", unsigned=True, minimum=1)
            freq = f if f is not None else 1
        parser = registry.lookup(STEPPABLE, typ)
        if parser is None:
            ni = registry.not_implemented(STEPPABLE)
            if typ in ni:
                ctx.not_implemented(el, ni[typ],
                                    f"steppable {typ} is a CompuCell3D steppable that is not implemented yet")
            elif typ in known_plugins:
                ctx.error(el, f"{typ} is a plugin, not a steppable", f'write <Plugin Name="{typ}">')
            else:
                ctx.error(el, f"unknown steppable '{typ}'", did_you_mean(typ, known_steppables, "steppables"))
            continue
        result = parser.parse(el, ctx)
        if parser.role == ROLE_INITIALIZER or parser.requires:     # plugins its init() loads
            init_parsers.append(parser)
        if parser.role == ROLE_INITIALIZER:
            if result is not None:
                initializers.append(result)
        else:
            steppables.append(result if isinstance(result, SteppableSpec)
                              else SteppableSpec(type=typ, frequency=freq, source=ctx.src(el)))

    # 5. implicit dependencies, in CompuCell3D's load order ---------------------------------
    load_order: list[str] = []

    def load(name: str, chain: tuple = ()) -> None:
        if name in load_order or name in chain:
            return
        entry = parsers.get(name)
        parser = entry[0] if entry else registry.plugin_by_canonical(name)
        params = entry[1] if entry else None
        if parser is not None:
            for dep in parser.dependencies(params)[0]:
                load(dep, chain + (name,))
        load_order.append(name)

    for p in plugins:                                   # plugin init phase
        load(p.name)
    for parser in init_parsers:                         # steppable init phase
        for dep in parser.requires:
            load(dep)
    for p in plugins:                                   # extraInit phase
        parser, params = parsers[p.name]
        for dep in parser.dependencies(params)[1]:
            load(dep)
    explicit = {p.name for p in plugins}
    implicit = [n for n in load_order if n not in explicit]

    surface_order = 1
    for p in plugins:
        if p.name == "SurfaceTracker" and p.params is not None:
            surface_order = p.params.neighbor_order
            break
        if p.name == "Surface":
            surface_order = p.params.neighbor_order or 1 if p.params is not None else 1
            break

    return ModelSpec(
        potts=potts if potts is not None else PottsSpec(dim=(1, 1, 1)),
        cell_types=cell_types,
        plugins=plugins,
        initializers=initializers,
        steppables=steppables,
        implicit=implicit,
        source_file=source_file,
        project=project,
        cc3d_version=version,
        xml_root=root,
        warnings=diag.warnings,
        load_order=load_order,
        surface_tracker_order=surface_order,
    )
