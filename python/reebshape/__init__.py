"""reebshape: topological shape analysis of triangle meshes, from Python.

The same pipeline as the ``reebshape`` command line, with the same option names and defaults and
the same results: mesh -> field f -> Reeb graph -> enhanced skeleton -> segmentation.

>>> import reebshape as rs
>>> m = rs.read_mesh("data/human/human_man.obj")   # or rs.Mesh(V, F) from numpy arrays
>>> m.vertices.shape, m.faces.dtype                 # views of the C++ mesh, no copy
((6890, 3), dtype('uint32'))
>>> f = rs.compute_field(m, "features")             # f.values, f.feature_points
>>> g = rs.reeb_graph(m, f, simplify=0.02)          # g.nodes, g.arcs, g.loops, g.vertex_arc
>>> s = rs.skeleton(m)                              # s.constrictions, s.junctions, s.joints, s.bones
>>> seg = rs.segment(m)                             # seg.labels (per triangle), seg.levels
>>> png = rs.render(m, view="iso", face_labels=seg) # PNG bytes

Results share one pipeline run: ``s.graph``, ``s.field``, ``seg.skeleton`` are the run's own
stages. Their ``to_json()`` is the document the CLI writes (reebshape.reebgraph/1, .skeleton/1,
.segmentation/1). Arrays are read-only numpy views of the C++ data (their base keeps it alive);
see each attribute's doc for where a copy is made.

Retrieval by parts (Tierny et al. 2007, 2009; as ``reebshape index``):

>>> sig = rs.signature("data/hand/hand_lowres.obj")  # sig.kinds, sig.area_ratio, sig.distortion
>>> rs.distance(sig, rs.signature(m))                # or rs.match(a, b).pairs: matched charts
>>> with rs.Library("shapes.db", "create") as lib:   # an SQLite shape library
...     lib.add(["data/hand/hand_lowres.obj", "data/torus/torus.obj"], classes="demo")
...     hits = lib.query("hand_lowres", top=5)        # QueryHit: id, cls, distance, pairs

Errors: bad input raises InputError (a ValueError, and an Error) with the CLI's one-line
message; other failures raise Error (a RuntimeError).
"""

import inspect as _inspect
import textwrap as _textwrap

from . import _reebshape as _rs
from ._reebshape import (  # noqa: F401  (the public names)
    AddOutcome,
    Bone,
    Constriction,
    ContourMeasures,
    ContourSample,
    CriticalPoint,
    Error,
    Field,
    Graph,
    GraphArc,
    GraphNode,
    InputError,
    Joint,
    Junction,
    JunctionCut,
    Library,
    Match,
    Mesh,
    QueryHit,
    Segment,
    Segmentation,
    SegmentationLevel,
    ShapeRecord,
    Signature,
    Skeleton,
    SkeletonArc,
    SkeletonNode,
    charts,
    distance,
    match,
    polygon_labels,
    read_mesh,
    signature,
    triangle_labels,
)

__version__ = _rs.__version__

#: The id meaning "none" in uint32 arrays (Graph.vertex_arc of a node's vertex, ...).
INVALID = _rs.INVALID
#: The default `simplify` of skeleton() and segment() (reeb_graph() keeps the exact graph).
SKELETON_SIMPLIFY_PERSISTENCE = _rs.SKELETON_SIMPLIFY_PERSISTENCE
#: The field names compute_field() and the `field` arguments accept.
FIELD_KINDS = tuple(_rs.FIELD_KINDS)
#: The `method` names of match(), distance(), Library.query() and Library.matrix().
MATCH_METHODS = tuple(_rs.MATCH_METHODS)
#: The `unfold` names of signature() and charts().
UNFOLD_METHODS = tuple(_rs.UNFOLD_METHODS)

if _rs.HAVE_RENDER:
    from ._reebshape import render  # noqa: F401

for _name in list(globals()):
    _obj = globals()[_name]
    if isinstance(_obj, type) and getattr(_obj, "__module__", "").startswith("reebshape."):
        _obj.__module__ = "reebshape"

_GROUP_TITLES = {
    "field": "Field options (as `reebshape field`; they apply when `field` is a name)",
    "graph": "Reeb graph options",
    "skeleton": "Skeleton options (as `reebshape skeleton`)",
    "segment": "Segmentation options (as `reebshape segment`)",
}

_FIELD_DOC = (
    "A field name ({kinds}), a Field from compute_field() (its values are used as they are, and "
    "the results name it as the CLI does), a file of one value per vertex (as the CLI's --field "
    "FILE; a file named like a kind is given as ./NAME), or an array of one value per vertex (a "
    "field named \"given\")."
)


def _entry(name, default, text):
    return [f"{name} : default {default!r}",
            _textwrap.fill(text, width=96, initial_indent="    ", subsequent_indent="    ")]


def _document(function, stage, summary, returns, extra=()):
    """Gives `function(mesh, field, **options)` the signature and docstring of its stage's
    options, whose defaults are read from the library (a default-constructed PipelineParams)."""
    options = _rs.options(stage)
    P = _inspect.Parameter
    parameters = [P("mesh", P.POSITIONAL_OR_KEYWORD),
                  P("field", P.POSITIONAL_OR_KEYWORD, default=_rs.DEFAULT_FIELD)]
    parameters += [P(name, P.KEYWORD_ONLY, default=default) for name, default, _ in extra]
    parameters += [P(name, P.KEYWORD_ONLY, default=default) for name, _, default, _ in options]
    function.__signature__ = _inspect.Signature(parameters)

    lines = [summary, "", "Parameters", "----------", "mesh : Mesh"]
    lines += _entry("field", _rs.DEFAULT_FIELD, _FIELD_DOC.format(kinds=", ".join(FIELD_KINDS)))
    for name, default, text in extra:
        lines += _entry(name, default, text)
    group = None
    for name, option_group, default, text in options:
        if option_group != group:
            group = option_group
            lines += ["", _GROUP_TITLES[group] + ":"]
        lines += _entry(name, default, text)
    lines += ["", "Returns", "-------", returns, "",
              "Raises InputError (a ValueError) with the CLI's message on bad input, TypeError on an",
              "unknown option or an option of the wrong type."]
    function.__doc__ = "\n".join(lines)
    return function


def compute_field(mesh, field=_rs.DEFAULT_FIELD, **options):
    return _rs.run(mesh, field, "field", options)


def reeb_graph(mesh, field=_rs.DEFAULT_FIELD, **options):
    return _rs.run(mesh, field, "graph", options)


def skeleton(mesh, field=_rs.DEFAULT_FIELD, **options):
    return _rs.run(mesh, field, "skeleton", options)


def segment(mesh, field=_rs.DEFAULT_FIELD, *, level=None, **options):
    return _rs.run(mesh, field, "segmentation", options, level)


_document(compute_field, "field",
          "The Morse function f on the mesh, one value per vertex (as `reebshape field --type`).",
          "Field\n    .values (n,) float64 view, .name, .kind, .parameters, .feature_points (features).")
_document(reeb_graph, "graph",
          "The Reeb graph of f: how its level-set contours appear, split, merge and vanish (as\n"
          "`reebshape reeb`): exact and augmented, simplified by persistence or area when asked.",
          "Graph\n    .nodes, .arcs, .loops, .components, .vertex_arc, .face_arc (uint32 views),\n"
          "    .critical_points, .simplification, .field, .to_json() (reebshape.reebgraph/1).")
_document(skeleton, "skeleton",
          "The enhanced topological skeleton E(f, g) (Tierny et al. 2008; as `reebshape skeleton`):\n"
          "the Reeb graph of f (simplified by default, as the CLI), contours sampled along every arc\n"
          "with their measures g, the constrictions, the limb junctions, and the deformation skeleton\n"
          "(joints, bones).",
          "Skeleton\n    .nodes, .arcs (contour samples, measures, polylines), .constrictions, .junctions,\n"
          "    .joints, .bones, .graph, .field, .to_json() (reebshape.skeleton/1).")
_document(segment, "segmentation",
          "The topology-driven hierarchical segmentation (as `reebshape segment`): core, limbs,\n"
          "parts between topological transitions, parts between constrictions and creases.",
          "Segmentation\n    .labels (per triangle, int32 view, at `level`), .polygon_labels() (per source\n"
          "    polygon, as `reebshape segment -o`), .levels, .segments, .skeleton, .graph, .field,\n"
          "    .to_json() (reebshape.segmentation/1).",
          extra=[("level", None, "the hierarchy level of .labels: 0 components, 1 core and limbs, 2 parts "
                  "between topological transitions, 3 parts between constrictions and creases; None: the "
                  "finest (3), as the CLI's --level")])

__all__ = [name for name in globals() if not name.startswith("_") and name != "annotations"]
