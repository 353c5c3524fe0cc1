"""The Python bindings against the CLI: same results on the bundled human (feature points, field
values, graph counts, every JSON document but its timings, segment labels), the CLI's error
messages, arrays shared without copies, every binding exercised.

Run by ctest (python/CMakeLists.txt) with PYTHONPATH=<build>/python, REEBSHAPE_CLI=<the CLI>,
REEBSHAPE_SOURCE_DIR and REEBSHAPE_TEST_TMP set; about 20 s.
"""

import gc
import inspect
import json
import os
import pathlib
import shutil

import numpy as np
import pytest

import reebshape as rs
from cli_helpers import SOURCE, assert_releases_gil, cli, cli_error

HUMAN = str(SOURCE / "data" / "human" / "human_man.obj")


@pytest.fixture(scope="session")
def tmp():
    root = pathlib.Path(os.environ.get("REEBSHAPE_TEST_TMP", "/tmp/reebshape_pytest"))
    shutil.rmtree(root, ignore_errors=True)
    root.mkdir(parents=True)
    return root




def load(path):
    return json.loads(pathlib.Path(path).read_text())


def without_seconds(doc):
    doc = dict(doc)
    doc.pop("seconds")
    return doc


def read_ints(path):
    return np.array([int(x) for x in pathlib.Path(path).read_text().split()], dtype=np.int64)


def read_floats(path):
    return np.array([float(x) for x in pathlib.Path(path).read_text().split()])


def quad_torus(path, n=24, m=12):
    """A torus of n x m quads as OBJ (source polygons that are not triangles)."""
    lines = []
    for i in range(n):
        for j in range(m):
            u, v = 2 * np.pi * i / n, 2 * np.pi * j / m
            r = 1 + 0.35 * np.cos(v)
            lines.append(f"v {r * np.cos(u):.9f} {r * np.sin(u):.9f} {0.35 * np.sin(v) + 0.2 * np.cos(u):.9f}")
    for i in range(n):
        for j in range(m):
            a, b = i * m + j, ((i + 1) % n) * m + j
            c, d = ((i + 1) % n) * m + (j + 1) % m, i * m + (j + 1) % m
            lines.append(f"f {a + 1} {b + 1} {c + 1} {d + 1}")
    path.write_text("\n".join(lines) + "\n")
    return str(path)


# --- the CLI's outputs on the human, made once -------------------------------------------------

@pytest.fixture(scope="session")
def human_cli(tmp):
    d = tmp / "cli"
    d.mkdir()
    out = {}
    r = cli("field", HUMAN, "--type", "features", "--json", "-o", d / "features.txt")
    out["field_report"] = json.loads(r.stdout)
    out["features"] = read_floats(d / "features.txt")
    cli("field", HUMAN, "--type", "height", "--axis", "z", "-o", d / "height.txt")
    out["height"] = read_floats(d / "height.txt")
    cli("reeb", HUMAN, "--simplify", "0.02", "-o", d / "graph.json", "--labels", d / "graph.seg")
    out["graph"], out["graph_labels"] = load(d / "graph.json"), read_ints(d / "graph.seg")
    cli("reeb", HUMAN, "-o", d / "exact.json")
    out["exact"] = load(d / "exact.json")
    cli("reeb", HUMAN, "--field", "geodesic", "--sources", "3,7", "--time-step", "2", "-o", d / "geodesic.json")
    out["geodesic"] = load(d / "geodesic.json")
    cli("skeleton", HUMAN, "-o", d / "skeleton.json", "--vertex-arcs", d / "vertex_arcs.txt")
    out["skeleton"], out["vertex_arcs"] = load(d / "skeleton.json"), read_ints(d / "vertex_arcs.txt")
    cli("segment", HUMAN, "-o", d / "segments.seg", "--hierarchy", d / "segments.json")
    out["segments"], out["hierarchy"] = read_ints(d / "segments.seg"), load(d / "segments.json")
    cli("segment", HUMAN, "--level", "1", "-o", d / "level1.seg")
    out["level1"] = read_ints(d / "level1.seg")
    return out


@pytest.fixture(scope="session")
def human():
    return rs.read_mesh(HUMAN)


@pytest.fixture(scope="session")
def features(human):
    return rs.compute_field(human, "features")


@pytest.fixture(scope="session")
def human_skeleton(human):
    return rs.skeleton(human)


@pytest.fixture(scope="session")
def human_segmentation(human):
    return rs.segment(human)


# --- package ---------------------------------------------------------------------------------

def test_package():
    assert rs.__version__.count(".") == 2
    assert issubclass(rs.InputError, ValueError) and issubclass(rs.InputError, rs.Error)
    assert issubclass(rs.Error, RuntimeError)
    assert "features" in rs.FIELD_KINDS and "curvature-index" in rs.FIELD_KINDS
    assert rs.INVALID == 2**32 - 1
    assert rs.Mesh.__module__ == "reebshape"


def test_help_shows_the_library_defaults():
    sig = inspect.signature(rs.skeleton)
    assert sig.parameters["simplify"].default == rs.SKELETON_SIMPLIFY_PERSISTENCE == 0.02
    assert sig.parameters["field"].default == "features"
    assert sig.parameters["g"].default == "curvature"
    assert sig.parameters["axis"].default == (0.0, 1.0, 0.0)
    assert sig.parameters["intrinsic_delaunay"].default is True
    assert "merge_area" not in sig.parameters  # a segmentation option
    assert inspect.signature(rs.reeb_graph).parameters["simplify"].default == 0.0
    seg = inspect.signature(rs.segment).parameters
    assert seg["level"].default is None and seg["merge_area"].default == 0.005
    doc = rs.skeleton.__doc__
    for text in ("simplify : default 0.02", "prominence : default", "Skeleton options", "Returns", "InputError"):
        assert text in doc
    assert "time_step" in rs.compute_field.__doc__ and "simplify" not in inspect.signature(rs.compute_field).parameters
    assert "view" in rs.render.__doc__


# --- meshes and the no-copy views ------------------------------------------------------------

def test_read_mesh(human):
    assert human.file == HUMAN and human.format == "obj" and not human.gzip
    assert (human.vertex_count, human.face_count) == (6890, 13776)
    assert human.source_face_count == 13776 and human.triangle_polygon is None
    assert "6890 vertices" in repr(human)


def test_mesh_arrays_are_views(human):
    v, f = human.vertices, human.faces
    assert v.shape == (6890, 3) and v.dtype == np.float64
    assert f.shape == (13776, 3) and f.dtype == np.uint32
    for a in (v, f):
        assert not a.flags.owndata and not a.flags.writeable
        assert a.base is human
    assert np.shares_memory(human.vertices, v) and np.shares_memory(human.faces, f)
    with pytest.raises(ValueError):
        v[0, 0] = 1.0
    # The view keeps the mesh alive.
    m = rs.read_mesh(HUMAN)
    w = m.vertices
    first = w[0].copy()
    del m
    gc.collect()
    assert np.array_equal(w[0], first)


def test_mesh_from_arrays_round_trip(human):
    V, F = human.vertices, human.faces
    m = rs.Mesh(V, F)
    assert m.file is None and m.format is None
    assert np.array_equal(m.vertices, V) and np.array_equal(m.faces, F)
    assert not np.shares_memory(m.vertices, V)  # the mesh owns its copy
    # Other dtypes and layouts convert.
    m2 = rs.Mesh(np.asfortranarray(V.astype(np.float32)), F.astype(np.int64))
    assert np.allclose(m2.vertices, V, atol=1e-6) and np.array_equal(m2.faces, F)
    m3 = rs.Mesh(V.tolist(), F.astype(np.int32)[:, ::-1][:, ::-1])
    assert np.array_equal(m3.vertices, V)
    # The same field as from the file.
    assert np.array_equal(rs.compute_field(m, "height").values, rs.compute_field(human, "height").values)


def test_mesh_from_bad_arrays():
    V = np.zeros((3, 3))
    with pytest.raises(rs.InputError, match=r"face 0 uses vertex 3, out of range"):
        rs.Mesh(V, [[0, 1, 3]])
    with pytest.raises(rs.InputError, match=r"vertex -1"):
        rs.Mesh(V, [[0, 1, -1]])
    with pytest.raises(rs.InputError, match=r"\(n, 3\)"):
        rs.Mesh(np.zeros((3, 2)), [[0, 1, 2]])
    with pytest.raises(rs.InputError, match=r"integers"):
        rs.Mesh(V, [[0.0, 1.0, 2.0]])
    with pytest.raises(rs.InputError, match=r"non-finite"):
        rs.Mesh([[0, 0, 0], [1, 0, np.nan], [0, 1, 0]], [[0, 1, 2]])


def test_bad_file_raises_the_cli_message(tmp):
    bad = tmp / "bad.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n")
    expected = cli_error("skeleton", bad, "-o", tmp / "never.json")
    assert str(bad) in expected
    with pytest.raises(rs.InputError) as e:
        rs.read_mesh(str(bad))
    assert str(e.value) == expected
    with pytest.raises(rs.InputError) as e:
        rs.read_mesh(bad)  # a pathlib.Path
    assert str(e.value) == expected
    missing = tmp / "missing.obj"
    with pytest.raises(rs.InputError) as e:
        rs.read_mesh(missing)
    assert str(e.value) == cli_error("skeleton", missing, "-o", tmp / "never.json")


def test_pipeline_error_names_the_file_as_the_cli(tmp):
    degenerate = tmp / "degenerate.off"
    degenerate.write_text("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 0 0\n3 1 1 2\n")
    m = rs.read_mesh(degenerate)
    with pytest.raises(rs.InputError) as e:
        rs.skeleton(m)
    assert str(e.value) == cli_error("skeleton", degenerate, "-o", tmp / "never.json")
    with pytest.raises(rs.InputError) as e:
        rs.reeb_graph(m)
    assert str(e.value) == cli_error("reeb", degenerate, "-o", tmp / "never.json")
    # Without a file, the message alone.
    with pytest.raises(rs.InputError, match=r"^the mesh has no face with three distinct vertices$"):
        rs.reeb_graph(rs.Mesh(m.vertices, m.faces))


# --- fields ----------------------------------------------------------------------------------

def test_features_equal_the_cli(human, features, human_cli):
    report = human_cli["field_report"]
    assert features.name == features.kind == "features"
    assert features.feature_points.tolist() == [p["vertex"] for p in report["feature_points"]]
    assert features.feature_components.tolist() == [p["component"] for p in report["feature_points"]]
    assert features.parameters == report["parameters"]
    assert np.array_equal(features.values, human_cli["features"])  # shortest round-trip text: exact
    assert len(features) == human.vertex_count
    v = features.values
    assert v.dtype == np.float64 and not v.flags.owndata and v.base is features
    assert features.mesh is human
    assert features.seconds["field"] > 0


def test_field_parameters(human, human_cli):
    z = rs.compute_field(human, "height", axis="z")
    assert np.array_equal(z.values, human_cli["height"])
    assert z.parameters == {"axis": [0.0, 0.0, 1.0]}
    for axis in ((0, 0, 1), [0.0, 0.0, 1.0], "0,0,1", np.array([0.0, 0.0, 1.0])):
        assert np.array_equal(rs.compute_field(human, "height", axis=axis).values, z.values)
    g = rs.compute_field(human, "dijkstra", sources=[3, 7])
    assert g.parameters["sources"] == [3, 7] and g.values[3] == 0 and g.values[7] == 0
    assert np.array_equal(rs.compute_field(human, "dijkstra", sources="3,7").values, g.values)
    assert rs.compute_field(human, "dijkstra", sources=5).parameters["sources"] == [5]
    assert rs.compute_field(human, "curvature-index", radius=0.05).parameters == {"radius": 0.05}
    assert rs.compute_field(human, "mean").feature_points.size == 0


def test_field_errors_carry_the_cli_messages(human, tmp):
    with pytest.raises(rs.InputError) as e:
        rs.compute_field(human, "height", axis="w")
    assert str(e.value) == cli_error("field", HUMAN, "--type", "height", "--axis", "w", "-o", tmp / "x.txt")
    with pytest.raises(rs.InputError) as e:
        rs.compute_field(human, "geodesic", sources=[999999])
    assert str(e.value) == cli_error("field", HUMAN, "--type", "geodesic", "--sources", "999999", "-o", tmp / "x.txt")
    with pytest.raises(rs.InputError, match="--axis: the direction is zero"):
        rs.compute_field(human, "height", axis=(0, 0, 0))
    with pytest.raises(rs.InputError, match="unknown measure"):
        rs.skeleton(human, g="girth")
    with pytest.raises(TypeError, match="unexpected keyword argument 'simplify'"):
        rs.compute_field(human, simplify=0.1)
    with pytest.raises(TypeError, match="unexpected keyword argument 'bogus'"):
        rs.skeleton(human, bogus=1)
    with pytest.raises(TypeError, match="samples: expected a non-negative integer"):
        rs.skeleton(human, samples=-3)
    with pytest.raises(TypeError, match="intrinsic_delaunay: expected a bool"):
        rs.compute_field(human, intrinsic_delaunay=1)
    with pytest.raises(TypeError, match="time_step: expected a number"):
        rs.compute_field(human, time_step="2")
    with pytest.raises(TypeError, match="expected a field name"):
        rs.compute_field(human, {"not": "a field"})


def test_given_fields(human, tmp, human_cli):
    values = human.vertices[:, 1].copy()
    f = rs.compute_field(human, values)
    assert f.name == "given" and np.array_equal(f.values, values)
    path = tmp / "y.txt"
    path.write_text("".join(f"{x!r}\n" for x in values))
    g = rs.reeb_graph(human, str(path))
    expected = load(tmp / "cli" / "graph.json")  # for the structure only
    cli("reeb", HUMAN, "--field", path, "-o", tmp / "given.json")
    assert without_seconds(json.loads(g.to_json())) == without_seconds(load(tmp / "given.json"))
    assert g.field.name == "y.txt" and expected["format"] == "reebshape.reebgraph/1"
    with pytest.raises(rs.InputError, match="3 values for 6890 vertices"):
        rs.compute_field(human, [1.0, 2.0, 3.0])


# --- Reeb graph ------------------------------------------------------------------------------

def check_graph_equals_cli(g, doc):
    assert without_seconds(json.loads(g.to_json())) == without_seconds(doc)
    assert (len(g.nodes), len(g.arcs), g.loops, g.components) == (
        len(doc["nodes"]), len(doc["arcs"]), doc["loops"], doc["components"])


def test_reeb_graph_equals_the_cli(human, features, human_cli):
    doc = human_cli["graph"]
    by_name = rs.reeb_graph(human, "features", simplify=0.02)
    check_graph_equals_cli(by_name, doc)
    from_field = rs.reeb_graph(human, features, simplify=0.02)  # the computed field, not recomputed
    check_graph_equals_cli(from_field, doc)
    assert from_field.field.feature_points.tolist() == doc["field"]["feature_points"]
    assert from_field.simplified and from_field.simplification == doc["simplification"]
    exact = rs.reeb_graph(human, features)
    check_graph_equals_cli(exact, human_cli["exact"])
    assert not exact.simplified and exact.simplification is None
    geodesic = rs.reeb_graph(human, "geodesic", sources=[3, 7], time_step=2.0)
    check_graph_equals_cli(geodesic, human_cli["geodesic"])


def test_reeb_graph_arrays(human, features, human_cli):
    g = rs.reeb_graph(human, features, simplify=0.02)
    nodes, arcs = g.nodes, g.arcs
    doc = human_cli["graph"]
    assert [(n.vertex, n.type, n.value) for n in nodes] == [(n["vertex"], n["type"], n["value"]) for n in doc["nodes"]]
    assert [(a.lower, a.upper) for a in arcs] == [(a["from"], a["to"]) for a in doc["arcs"]]
    for name, length, dtype in (("vertex_arc", human.vertex_count, np.uint32), ("vertex_node", human.vertex_count, np.uint32),
                                ("face_arc", human.face_count, np.uint32), ("node_component", len(nodes), np.uint32),
                                ("arc_area", len(arcs), np.float64)):
        a = getattr(g, name)
        assert a.shape == (length,) and a.dtype == dtype and not a.flags.owndata and a.base is g, name
    assert np.array_equal(g.node_component, [n["component"] for n in doc["nodes"]])
    assert np.allclose(g.arc_area, [a["area"] for a in doc["arcs"]], rtol=0, atol=0)
    # Every vertex is on an arc or is a node.
    va = g.vertex_arc
    assert np.all((va == rs.INVALID) == (g.vertex_node != rs.INVALID))
    for a in range(len(arcs)):
        vs = g.arc_vertices(a)
        assert len(vs) == doc["arcs"][a]["vertex_count"] and np.all(va[vs] == a)
        assert np.all(np.diff(features.values[vs]) >= 0)
    with pytest.raises(IndexError):
        g.arc_vertices(len(arcs))
    # Per face arcs = the CLI's --labels (per source polygon; -1 for a face with a repeated vertex).
    labels = np.where(g.face_arc == rs.INVALID, -1, g.face_arc.astype(np.int64))
    assert np.array_equal(rs.polygon_labels(human, labels), human_cli["graph_labels"])
    cps = g.critical_points
    assert sum(c.type == "minimum" for c in cps) == doc["critical_points"]["minima"]
    assert sum(c.multiplicity for c in cps if c.type == "saddle") == doc["critical_points"]["saddles"]
    assert g.mesh is human and g.field.name == "features" and "nodes" in repr(g)


def test_field_from_another_mesh_is_refused(human, features):
    other = rs.Mesh(human.vertices, human.faces)
    with pytest.raises(rs.InputError, match="another mesh"):
        rs.reeb_graph(other, features)
    with pytest.raises(rs.InputError, match="field options"):
        rs.reeb_graph(human, features, neighbourhood=0.1)


# --- skeleton --------------------------------------------------------------------------------

def test_skeleton_equals_the_cli(human_skeleton, human_cli):
    s, doc = human_skeleton, human_cli["skeleton"]
    assert without_seconds(json.loads(s.to_json())) == without_seconds(doc)
    assert len(s.constrictions) == len(doc["constrictions"]) > 0
    assert len(s.junctions) == len(doc["junctions"]) > 0  # where the limbs join the body
    assert len(s.joints) == len(doc["joints"]) and len(s.bones) == len(doc["bones"])
    assert [j.kind for j in s.joints] == [d["kind"] for d in doc["joints"]]
    assert len(s.joints) == len(s.nodes) + len(s.constrictions) + len(s.junctions)
    assert len(s.nodes) == len(doc["nodes"]) and len(s.arcs) == len(doc["arcs"])
    assert s.measure == doc["measure"] == "curvature"
    # --vertex-arcs: per vertex its arc, -1 for a node.
    va = s.graph.vertex_arc
    assert np.array_equal(np.where(va == rs.INVALID, -1, va.astype(np.int64)), human_cli["vertex_arcs"])
    # The graph and field it stands on are the run's.
    assert s.graph.loops == doc["loops"] and s.graph.simplified
    assert s.field.feature_points.size > 0


def test_skeleton_records(human_skeleton, human_cli):
    s, doc = human_skeleton, human_cli["skeleton"]
    for k, d in zip(s.constrictions, doc["constrictions"]):
        assert (k.arc, k.f, k.g, k.prominence, k.perimeter, k.closed) == (d["arc"], d["f"], d["g"], d["prominence"],
                                                                          d["perimeter"], d["closed"])
        assert k.fine is d["fine"]
        assert k.neck is d["neck"]
        assert list(k.centroid) == d["centroid"]
        assert np.array_equal(k.contour, d["contour"]) and not k.contour.flags.owndata
    for k, d in zip(s.junctions, doc["junctions"]):
        assert (k.arc, k.node, k.f, k.perimeter, k.share, k.closed) == (d["arc"], d["node"], d["f"], d["perimeter"],
                                                                        d["share"], d["closed"])
        assert list(k.centroid) == d["centroid"] and k.sample < len(s.arcs[k.arc].samples)
        assert np.array_equal(k.contour, d["contour"]) and not k.contour.flags.owndata
    for j, d in zip(s.joints, doc["joints"]):
        assert list(j.position) == d["position"] and (j.kind, j.f) == (d["kind"], d["f"])
        assert j.node == d.get("node") and j.constriction == d.get("constriction")
        assert j.junction == d.get("junction") and j.arc == d.get("arc")
        if j.kind in ("constriction", "junction"):
            assert np.array_equal(j.contour, d["contour"]) and j.closed == d["closed"] and len(j.contour) > 0
        else:
            assert j.contour.shape == (0, 3) and j.node is not None
    for b, d in zip(s.bones, doc["bones"]):
        assert (b.from_, b.to, b.arc) == (d["from"], d["to"], d["arc"])
        assert np.array_equal(b.polyline, d["polyline"])
    for a, d in zip(s.arcs, doc["arcs"]):
        assert (a.from_, a.to) == (d["from"], d["to"]) and np.array_equal(a.polyline, d["polyline"])
        assert [x.f for x in a.samples] == [x["f"] for x in d["samples"]]
        assert [x.curvature for x in a.measures] == [x["g"]["curvature"] for x in d["samples"]]
        for sample in a.samples[:2]:
            assert sample.polyline.shape == (len(sample.edges), 3)
    for n, d in zip(s.nodes, doc["nodes"]):
        assert (n.vertex, n.type, n.value, list(n.position)) == (d["vertex"], d["type"], d["value"], d["position"])
    # Records are views into the run: the lists keep it alive.
    bones = rs.skeleton(rs.read_mesh(HUMAN), samples=8).bones
    gc.collect()
    assert all(b.polyline.shape[1] == 3 for b in bones)


def test_skeleton_options(human):
    s = rs.skeleton(human, samples=6, g="perimeter", simplify=0.05)
    doc = json.loads(s.to_json())
    assert doc["parameters"]["samples"] == 6 and doc["measure"] == "perimeter"
    assert doc["simplification"]["parameters"]["persistence"] == 0.05
    assert all(len(a.samples) <= 6 for a in s.arcs)
    exact = rs.skeleton(human, simplify=0)
    assert "simplification" not in json.loads(exact.to_json())
    none = rs.skeleton(human, junctions=False)
    doc = json.loads(none.to_json())
    assert none.junctions == [] and doc["junctions"] == [] and doc["parameters"]["junctions"] is False
    assert "junction" not in {j.kind for j in none.joints}
    wide = json.loads(rs.skeleton(human, junction_share=0.9, junction_offset=1.0, junction_splits=True).to_json())
    assert (wide["parameters"]["junction_share"], wide["parameters"]["junction_offset"]) == (0.9, 1.0)
    assert wide["parameters"]["junction_splits"] is True
    flare = json.loads(rs.skeleton(human, junction_core_share=0.5, junction_widening=3.0,
                                   junction_min_length=1.5).to_json())["parameters"]
    assert (flare["junction_core_share"], flare["junction_widening"], flare["junction_min_length"]) == (0.5, 3.0, 1.5)
    with pytest.raises(TypeError, match="junctions: expected a bool"):
        rs.skeleton(human, junctions=1)
    with pytest.raises(TypeError, match="junction_widening: expected a number"):
        rs.skeleton(human, junction_widening="wide")


def test_junction_defaults_are_the_clis(human_cli):
    sig = inspect.signature(rs.skeleton).parameters
    written = human_cli["skeleton"]["parameters"]
    for key in ("junctions", "junction_splits", "junction_share", "junction_offset", "junction_core_share",
                "junction_widening", "junction_min_length"):
        assert sig[key].default == written[key], key
    assert sig["junctions"].default is True and "junction_share : default" in rs.skeleton.__doc__
    assert (sig["junction_core_share"].default, sig["junction_widening"].default,
            sig["junction_min_length"].default) == (1 / 3, 2.5, 0.0)
    assert "junction_widening : default" in rs.skeleton.__doc__
    # The segmentation's skeleton options are the same keywords with the same defaults.
    seg = inspect.signature(rs.segment).parameters
    for key in ("junction_core_share", "junction_widening", "junction_min_length"):
        assert seg[key].default == human_cli["hierarchy"]["skeleton"][key], key


def test_constriction_defaults_are_the_clis(human_cli):
    sig = inspect.signature(rs.skeleton).parameters
    written = human_cli["skeleton"]["parameters"]
    for key in ("min_rise", "taper_prominence", "fine_curvature_radius", "perimeter_tolerance"):
        assert sig[key].default == written[key], key
    assert (sig["min_rise"].default, sig["taper_prominence"].default, sig["fine_curvature_radius"].default) == (
        0.002, 0.05, 0.0)
    assert "no effect" in rs.skeleton.__doc__.split("perimeter_tolerance : default")[1].split(" : default")[0]
    # refine is a features option, as neighbourhood, tolerance and merge.
    for function in (rs.compute_field, rs.reeb_graph, rs.skeleton, rs.segment):
        assert inspect.signature(function).parameters["refine"].default is True
    assert human_cli["field_report"]["parameters"]["refine"] is True
    assert human_cli["skeleton"]["field"]["parameters"]["refine"] is True
    assert "refine : default True" in rs.compute_field.__doc__


def test_constriction_options(human):
    s = rs.skeleton(human, min_rise=0.001, taper_prominence=0.08, fine_curvature_radius=0.5)
    doc = json.loads(s.to_json())
    p = doc["parameters"]
    assert (p["min_rise"], p["taper_prominence"], p["fine_curvature_radius"]) == (0.001, 0.08, 0.5)
    assert [k.fine for k in s.constrictions] == [k["fine"] for k in doc["constrictions"]]
    assert all(isinstance(k.fine, bool) for k in s.constrictions)
    with pytest.raises(TypeError, match="fine_curvature_radius: expected a number"):
        rs.skeleton(human, fine_curvature_radius=True)
    plain = rs.compute_field(human, "features", refine=False)
    assert plain.parameters["refine"] is False
    with pytest.raises(TypeError, match="refine: expected a bool"):
        rs.compute_field(human, refine=1)


# --- segmentation ----------------------------------------------------------------------------

def test_segmentation_equals_the_cli(human, human_segmentation, human_cli):
    seg = human_segmentation
    assert seg.level == 3
    labels = seg.labels
    assert labels.shape == (human.face_count,) and labels.dtype == np.int32
    assert not labels.flags.owndata and labels.base is seg
    assert np.array_equal(seg.polygon_labels(), human_cli["segments"])
    assert np.array_equal(labels, human_cli["segments"])  # a triangle mesh: one polygon per triangle
    assert without_seconds(json.loads(seg.to_json())) == without_seconds(human_cli["hierarchy"])
    assert seg.segment_count == labels.max() + 1
    level1 = rs.segment(human, level=1)
    assert np.array_equal(level1.polygon_labels(), human_cli["level1"])


def test_segmentation_records(human_segmentation, human_cli):
    seg, doc = human_segmentation, human_cli["hierarchy"]
    assert len(seg.levels) == len(doc["levels"]) == 4
    for level, d in zip(seg.levels, doc["levels"]):
        assert level.segments == d["segments"]
        assert level.labels.max() + 1 == len(d["segments"]) and not level.labels.flags.owndata
    assert np.array_equal(seg.levels[3].labels, seg.labels)
    assert len(seg.segments) == len(doc["segments"])
    for s, d in zip(seg.segments, doc["segments"]):
        assert (s.level, s.parent, s.children, s.faces, s.core, s.component) == (
            d["level"], d["parent"], d["children"], d["faces"], d["core"], d["component"])
        assert s.constrictions == [b["constriction"] for b in d["bounding_constrictions"]]
    assert seg.raw_pieces == doc["raw_pieces"] and seg.raw_labels.max() + 1 <= seg.raw_pieces
    assert len(seg.junctions) == len(doc["junction_cuts"]) and seg.notes == doc["notes"]
    for j, d in zip(seg.junctions, doc["junction_cuts"]):
        assert (j.arc, j.f, j.perimeter) == (d["arc"], d["f"], d["perimeter"])
        assert np.array_equal(j.contour, d["contour"]) and isinstance(j.closed, bool) and j.sample >= 0
    assert set(seg.seconds) >= {"read", "field", "reeb", "skeleton", "segment", "total"}
    assert seg.seconds["segment"] > 0 and seg.mesh is seg.skeleton.mesh
    assert seg.crease_patches >= 1
    assert len(seg.skeleton.constrictions) == doc["constrictions"] and seg.graph.simplified


def test_segmentation_options(human):
    four = rs.segment(human, segments=4, creases=False)
    assert four.segment_count == 4
    doc = json.loads(four.to_json())
    assert doc["requested_segments"] == 4 and doc["parameters"]["creases"] is False
    with pytest.raises(rs.InputError, match=r"level: expected 0..3"):
        rs.segment(human, level=4)


def test_quad_mesh_labels_per_source_polygon(tmp):
    path = quad_torus(tmp / "quads.obj")
    m = rs.read_mesh(path)
    assert m.face_count == 2 * m.source_face_count and m.triangle_polygon.shape == (m.face_count,)
    cli("segment", path, "-o", tmp / "quads.seg", "--hierarchy", tmp / "quads.json")
    seg = rs.segment(m)
    assert np.array_equal(seg.polygon_labels(), read_ints(tmp / "quads.seg"))
    assert without_seconds(json.loads(seg.to_json())) == without_seconds(load(tmp / "quads.json"))
    per_triangle = rs.triangle_labels(m, seg.polygon_labels())
    assert per_triangle.shape == (m.face_count,)
    assert np.array_equal(rs.polygon_labels(m, per_triangle), seg.polygon_labels())
    g = rs.reeb_graph(m, "height", axis="z")
    assert g.loops == 1  # a torus
    cli("reeb", path, "--field", "height", "--axis", "z", "-o", tmp / "quads_graph.json")
    check_graph_equals_cli(g, load(tmp / "quads_graph.json"))


# --- pictures --------------------------------------------------------------------------------

@pytest.mark.skipif(not hasattr(rs, "render"), reason="built without rendering")
def test_render(human, features, human_segmentation, tmp):
    def size(png):
        assert png[:8] == b"\x89PNG\r\n\x1a\n"
        return int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
    png = rs.render(human, view="iso", size=(96, 64))
    assert isinstance(png, bytes) and size(png) == (96, 64)
    assert size(rs.render(human, size=(80, 60), vertex_scalar=features, isolines=5)) == (80, 60)
    assert size(rs.render(human, size=(80, 60), face_labels=human_segmentation, edges=True, flat=True)) == (80, 60)
    assert size(rs.render(human, view="front", size=(64, 64), vertex_scalar=features.values, title="f")) == (64, 64)
    # The same picture as the CLI's.
    labels = tmp / "render.seg"
    labels.write_text("".join(f"{x}\n" for x in human_segmentation.polygon_labels()))
    cli("render", HUMAN, "-o", tmp / "render.png", "--size", "120x90", "--view", "side", "--face-labels", labels)
    assert rs.render(human, view="side", size=(120, 90), face_labels=str(labels)) == (tmp / "render.png").read_bytes()
    assert rs.render(human, view="side", size=(120, 90), face_labels=human_segmentation.labels) == (
        tmp / "render.png").read_bytes()
    with pytest.raises(rs.InputError, match="view: expected"):
        rs.render(human, view="back")
    with pytest.raises(rs.Error, match="16..8192"):
        rs.render(human, size=(8, 8))


# --- the GIL ---------------------------------------------------------------------------------

def test_gil_is_released_during_the_pipeline(human):
    assert_releases_gil(lambda: rs.compute_field(human, "features"))
