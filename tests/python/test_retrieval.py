"""Retrieval by parts from Python against the CLI: signatures of bundled meshes (charts tiling the
surface, blobs round-tripping bit for bit), distances, and a shape library built by
`reebshape index add` and by rs.Library.add giving the same signatures, queries (`index query
--json`), matrices (`index matrix`), records, info and error messages.

Run by ctest with test_reebshape.py (python/CMakeLists.txt: PYTHONPATH, REEBSHAPE_CLI,
REEBSHAPE_SOURCE_DIR, REEBSHAPE_TEST_TMP); about 3 s.
"""

import csv
import json
import os
import pathlib
import pickle
import shutil

import numpy as np
import pytest

import reebshape as rs
from cli_helpers import SOURCE, assert_releases_gil, cli, cli_error

DATA = SOURCE / "data"
# Small bundled meshes (0.03-0.15 s a signature): disks only, a handle, fingers, a non-manifold teapot.
MESHES = {
    "sphere": str(DATA / "sphere" / "sphere.obj"),
    "torus": str(DATA / "torus" / "torus.obj"),
    "hand_lowres": str(DATA / "hand" / "hand_lowres.obj"),
    "teapot": str(DATA / "teapot-npm" / "teapot.off"),
}
CLASSES = {"sphere": "round", "torus": "round", "hand_lowres": "hand", "teapot": "object"}
TOL = 1e-12


@pytest.fixture(scope="session")
def tmp():
    # A folder of its own: test_reebshape.py owns (and empties) the root.
    root = pathlib.Path(os.environ.get("REEBSHAPE_TEST_TMP", "/tmp/reebshape_pytest")) / "retrieval"
    shutil.rmtree(root, ignore_errors=True)
    root.mkdir(parents=True)
    return root




@pytest.fixture(scope="session")
def signatures():
    return {name: rs.signature(path) for name, path in MESHES.items()}


@pytest.fixture(scope="session")
def libraries(tmp):
    """The same four meshes indexed by the CLI and by rs.Library.add (with the same classes)."""
    classes_csv = tmp / "classes.csv"
    classes_csv.write_text("model_id,class\n" + "".join(f"{k},{v}\n" for k, v in CLASSES.items()))
    cli_db, py_db = tmp / "cli.db", tmp / "py.db"
    cli("index", "add", cli_db, *MESHES.values(), "--classes", classes_csv)
    with rs.Library(py_db, "create") as lib:
        outcomes = lib.add(list(MESHES.values()), classes=CLASSES)
    return {"cli": str(cli_db), "py": str(py_db), "outcomes": outcomes}


# --- signatures ------------------------------------------------------------------------------

def test_signatures_of_bundled_meshes(signatures):
    for name, s in signatures.items():
        n = s.charts
        assert n > 0 and len(s.kinds) == n and set(s.kinds) <= {"disk", "annulus", "other"}
        for a in (s.area_ratio, s.f_lower, s.f_upper, s.arcs, s.lower_nodes, s.upper_nodes):
            assert a.shape == (n,) and not a.flags.writeable and a.base is s
        assert s.area_ratio.dtype == np.float64 and s.arcs.dtype == np.uint32
        assert abs(s.area_ratio.sum() - 1) < 1e-9 and (s.area_ratio > 0).all(), name
        assert ((0 <= s.f_lower) & (s.f_lower <= s.f_upper) & (s.f_upper <= 1)).all()
        assert (s.lower_nodes < s.node_count).all() and (s.upper_nodes < s.node_count).all()
        assert s.node_f.shape == (s.node_count,)
        assert s.distortion.shape == (n, 32) and s.distortion.dtype == np.float32  # SignatureParams' bins
        assert s.d2.shape == (64,) and s.d2.dtype == np.float32 and abs(float(s.d2.sum()) - 1) < 1e-5
        assert f"{n} charts" in repr(s)
    assert set(signatures["sphere"].kinds) == {"disk"} and signatures["sphere"].genus_loops == 0
    assert signatures["torus"].genus_loops == 1 and "annulus" in signatures["torus"].kinds
    assert signatures["hand_lowres"].faces == rs.read_mesh(MESHES["hand_lowres"]).face_count
    assert rs.Signature.__module__ == "reebshape"


def test_signature_of_a_mesh_equals_that_of_its_file(signatures):
    m = rs.read_mesh(MESHES["torus"])
    assert rs.signature(m) == signatures["torus"]
    assert rs.signature(pathlib.Path(MESHES["torus"])) == signatures["torus"]
    assert rs.signature(rs.Mesh(m.vertices, m.faces)).to_bytes() == signatures["torus"].to_bytes()
    assert rs.signature(m, bins=8).distortion.shape == (signatures["torus"].charts, 8)
    assert rs.signature(m, unfold="tutte") != signatures["torus"]


def test_charts_tile_the_mesh(signatures):
    m = rs.read_mesh(MESHES["hand_lowres"])
    s, face_chart = rs.charts(m)
    assert s == signatures["hand_lowres"]
    assert face_chart.shape == (m.face_count,) and face_chart.dtype == np.uint32
    assert ((face_chart < s.charts) | (face_chart == rs.INVALID)).all()
    v = m.vertices[m.faces]
    area = 0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1)
    inside = face_chart != rs.INVALID
    assert inside.all()  # a closed manifold: every face is in a chart
    # Charts are cut along level sets through faces, so whole faces give their shares approximately.
    share = np.bincount(face_chart, weights=area, minlength=s.charts) / area.sum()
    assert np.abs(share - s.area_ratio).max() < 0.01


def test_bytes_round_trip_bit_for_bit(signatures):
    for s in signatures.values():
        b = s.to_bytes()
        assert isinstance(b, bytes) and b[:4] == b"RSSG"
        t = rs.Signature.from_bytes(b)
        assert t.to_bytes() == b and t == s
        for name in ("area_ratio", "f_lower", "f_upper", "arcs", "distortion", "d2", "node_f"):
            x, y = getattr(s, name), getattr(t, name)
            assert x.dtype == y.dtype and x.tobytes() == y.tobytes()
        assert (t.kinds, t.node_count, t.genus_loops, t.area, t.faces) == (
            s.kinds, s.node_count, s.genus_loops, s.area, s.faces)
        u = pickle.loads(pickle.dumps(s))
        assert u.to_bytes() == b


def test_malformed_bytes_raise_input_error(signatures):
    b = signatures["hand_lowres"].to_bytes()
    for bad in (b"", b[:-1], b + b"\0", b"XXXX" + b[4:], b[:50] + bytes([b[50] ^ 1]) + b[51:]):
        with pytest.raises(rs.InputError, match=r"^signature blob: byte \d+: "):
            rs.Signature.from_bytes(bad)


def test_distances(signatures):
    for s in signatures.values():
        assert rs.distance(s, s) == 0
        assert rs.match(s, s).distance == 0
        for method in rs.MATCH_METHODS:
            assert rs.distance(s, s, method=method) == 0
    a, b = signatures["hand_lowres"], signatures["torus"]
    m = rs.match(a, b)
    assert m.distance == rs.distance(a, b) > 0
    assert m.pairs.shape == (len(m), 2) and m.pairs.dtype == np.uint32 and m.pairs.base is m
    assert m.pair_distances.shape == (len(m),) and m.pair_distances.dtype == np.float64
    assert (m.pairs[:, 0] < a.charts).all() and (m.pairs[:, 1] < b.charts).all()
    assert list(m.pairs[:, 0]) == sorted(m.pairs[:, 0])
    assert len(rs.match(a, b, method="d2")) == 0
    assert rs.distance(a, b, method="d2") == pytest.approx(float(np.abs(a.d2.astype(float) - b.d2).sum()))
    assert rs.distance(a, b, global_weight=0) != m.distance
    assert rs.distance(a, b, partial=True) != rs.distance(b, a, partial=True)
    with pytest.raises(rs.InputError, match="method: expected reeb-pattern, hungarian, hba or d2, got 'x'"):
        rs.distance(a, b, method="x")
    with pytest.raises(rs.InputError, match="attribute_weight"):
        rs.distance(a, b, attribute_weight=2)
    with pytest.raises(rs.InputError, match="signature_scale"):
        rs.match(a, b, signature_scale=0)
    with pytest.raises(rs.InputError, match="unfold: expected tutte, mean-value or harmonic"):
        rs.signature(MESHES["sphere"], unfold="conformal")


# --- the shape library against the CLI --------------------------------------------------------

def test_add_outcomes_and_records(libraries, signatures):
    outcomes = libraries["outcomes"]
    assert [o.id for o in outcomes] == list(MESHES)
    assert [o.status for o in outcomes] == ["added"] * 4
    assert [o.path for o in outcomes] == [str(pathlib.Path(p).resolve()) for p in MESHES.values()]
    assert [o.charts for o in outcomes] == [signatures[k].charts for k in MESHES]
    with rs.Library(libraries["py"], "rw") as lib:
        again = lib.add(list(MESHES.values()))
        assert [o.status for o in again] == ["unchanged"] * 4
    with rs.Library(libraries["cli"]) as c, rs.Library(libraries["py"]) as p:
        assert len(c) == len(p) == 4 and "torus" in p and "nope" not in p
        key = lambda r: (r.id, r.cls, r.path, r.content_hash, r.faces, r.charts)  # noqa: E731
        assert [key(r) for r in p.list()] == [key(r) for r in c.list()]
        assert [r.id for r in p.list()] == sorted(MESHES)
        assert {r.id: r.cls for r in p.list()} == CLASSES
        for name in MESHES:
            # What both stored is what rs.signature computes (the same defaults).
            assert p.signature(name).to_bytes() == c.signature(name).to_bytes() == signatures[name].to_bytes()
        assert p.signature_params == c.signature_params == json.loads(
            cli("index", "info", libraries["cli"], "--json").stdout)["signature_params"]


def same_hits(hits, doc):
    expected = doc["results"]
    assert [h.id for h in hits] == [r["id"] for r in expected]
    for h, r in zip(hits, expected):
        assert (h.cls, h.path) == (r["class"], r["path"])
        assert abs(h.distance - r["distance"]) <= TOL, (h.id, h.distance, r["distance"])
        assert h.pairs.tolist() == [[p["query_chart"], p["target_chart"]] for p in r["pairs"]]
        assert np.allclose(h.pair_distances, [p["distance"] for p in r["pairs"]], rtol=0, atol=TOL)


QUERY_OPTIONS = [
    ({}, []),
    ({"partial": True}, ["--partial"]),
    ({"method": "hungarian", "top": 2}, ["--method", "hungarian", "--top", "2"]),
    ({"method": "hba", "prefilter": 2, "global_weight": 0.0}, ["--method", "hba", "--prefilter", "2",
                                                               "--global-weight", "0"]),
    ({"method": "d2", "top": 0}, ["--method", "d2", "--top", "0"]),
]


@pytest.mark.parametrize("options,flags", QUERY_OPTIONS)
def test_query_equals_the_cli(libraries, options, flags):
    with rs.Library(libraries["py"]) as lib:
        for q in ["hand_lowres", MESHES["torus"]]:
            doc = json.loads(cli("index", "query", libraries["cli"], q, "--json", *flags).stdout)
            hits = lib.query(q, **options)
            same_hits(hits, doc)
            assert len(hits) == len(doc["results"])
            if q == "hand_lowres":
                assert "hand_lowres" not in [h.id for h in hits]  # a library shape is left out


def test_query_by_signature_or_mesh(libraries, signatures):
    with rs.Library(libraries["py"]) as lib:
        by_path = lib.query(MESHES["torus"], top=0)
        for q in (signatures["torus"], rs.read_mesh(MESHES["torus"])):
            hits = lib.query(q, top=0)
            assert [(h.id, h.distance) for h in hits] == [(h.id, h.distance) for h in by_path]
        assert by_path[0].id == "torus" and by_path[0].distance == 0
        assert by_path[1].distance == rs.distance(signatures["torus"], signatures[by_path[1].id])


def read_matrix(path):
    rows = list(csv.reader(pathlib.Path(path).read_text().splitlines()))
    return rows[0][1:], np.array([[float(x) for x in r[1:]] for r in rows[1:]])


MATRIX_OPTIONS = [({}, []), ({"method": "hba", "partial": True}, ["--method", "hba", "--partial"])]


@pytest.mark.parametrize("options,flags", MATRIX_OPTIONS)
def test_matrix_equals_the_cli(libraries, tmp, options, flags):
    out = tmp / "matrix.csv"
    cli("index", "matrix", libraries["cli"], "-o", out, *flags)
    cli_ids, cli_values = read_matrix(out)
    with rs.Library(libraries["py"]) as lib:
        ids, values = lib.matrix(**options)
    assert ids == cli_ids == sorted(MESHES)
    assert values.shape == (4, 4) and values.dtype == np.float64
    assert np.abs(values - cli_values).max() <= TOL
    assert (np.diag(values) == 0).all()


def test_info_equals_the_cli(libraries):
    doc = json.loads(cli("index", "info", libraries["cli"], "--json").stdout)
    with rs.Library(libraries["cli"]) as lib:
        assert lib.info() == doc
    with rs.Library(libraries["py"]) as lib:
        info = lib.info(integrity_check=False)
        assert info["shapes"] == 4 and info["classes"] == {"hand": 1, "object": 1, "round": 2}


def test_remove_as_the_cli(libraries, tmp):
    db = tmp / "remove.db"
    shutil.copy(libraries["py"], db)
    with rs.Library(db, "rw") as lib:
        with pytest.raises(rs.InputError) as e:
            lib.remove(["sphere", "nope"])
        assert str(e.value) == cli_error("index", "remove", db, "sphere", "nope")
        assert len(lib) == 4  # all or nothing
        assert lib.remove("sphere") == ["sphere"]
        assert [r.id for r in lib.list()] == ["hand_lowres", "teapot", "torus"]
    assert "sphere" not in cli("index", "list", db).stdout


def test_library_is_a_context_manager(libraries):
    with rs.Library(libraries["py"]) as lib:
        assert not lib.closed and lib.mode == "r" and "4 shapes" in repr(lib)
    assert lib.closed and "closed" in repr(lib)
    with pytest.raises(ValueError, match="closed"):
        len(lib)
    lib.close()  # again: nothing


def test_bad_inputs_raise_the_cli_messages(libraries, tmp):
    not_db = tmp / "not_a_library.db"
    not_db.write_text("hello\n")
    with pytest.raises(rs.InputError) as e:
        rs.Library(not_db)
    assert str(not_db) in str(e.value) and str(e.value) == cli_error("index", "info", not_db)
    missing = tmp / "missing.db"
    with pytest.raises(rs.InputError) as e:
        rs.Library(missing, "rw")
    assert str(e.value) == cli_error("index", "list", missing)
    assert not missing.exists()
    with pytest.raises(rs.InputError, match="mode: expected"):
        rs.Library(missing, "w")

    bad = tmp / "bad.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n")
    with rs.Library(libraries["py"]) as lib:
        for q in ("nope", str(tmp / "nope.obj"), str(bad)):
            with pytest.raises(rs.InputError) as e:
                lib.query(q)
            assert str(e.value) == cli_error("index", "query", libraries["py"], q)
        with pytest.raises(rs.InputError, match="no shape nope"):
            lib.signature("nope")
    with pytest.raises(rs.InputError) as e:
        rs.signature(str(bad))
    assert str(bad) in str(e.value)

    # A file that fails is reported, not raised, with the CLI's line; the others are added.
    db = tmp / "with_bad.db"
    with rs.Library(db, "create") as lib:
        outcomes = lib.add([str(bad), MESHES["hand_lowres"]], jobs=1)
    assert [o.status for o in outcomes] == ["failed", "added"] and outcomes[0].input_error
    r = cli("index", "add", tmp / "with_bad_cli.db", bad, MESHES["hand_lowres"], expect=2)
    assert r.stderr.strip() == "reebshape: " + outcomes[0].message and str(bad) in outcomes[0].message


def test_gil_is_released_during_signatures():
    assert_releases_gil(lambda: rs.signature(MESHES["torus"]))
