#!/usr/bin/python3
"""The CLI's JSON files against docs/formats/*.schema.json, and its .vtp mesh files parsed back.

Run by ctest (test `formats.schemas`) as
    /usr/bin/python3 tests/formats/test_schemas.py
with REEBSHAPE_CLI (the built executable), REEBSHAPE_SOURCE_DIR and REEBSHAPE_WORK_DIR in the
environment. Needs python3-jsonschema (scripts/setup installs it); exits 77 (skipped) without it.
Separate from the Python bindings' tests (tests/python/): this only runs the executable.
"""
import copy
import json
import os
import pathlib
import subprocess
import sys
import unittest
import xml.etree.ElementTree as ET

try:
    import jsonschema
except ImportError:
    print("python3-jsonschema is not installed: skipped")
    sys.exit(77)

CLI = os.environ.get("REEBSHAPE_CLI", "build/reebshape")
SOURCE = pathlib.Path(os.environ.get("REEBSHAPE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
WORK = pathlib.Path(os.environ.get("REEBSHAPE_WORK_DIR", "/tmp/reebshape-formats-test"))
HUMAN = SOURCE / "data" / "human" / "human_man.obj"


def cli(*args):
    r = subprocess.run([CLI, "-q", *map(str, args)], capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"reebshape {' '.join(map(str, args))}: exit {r.returncode}: {r.stderr}")
    return r.stdout


def load(name):
    with open(WORK / name) as f:
        return json.load(f)


def validator(name):
    with open(SOURCE / "docs" / "formats" / f"{name}.schema.json") as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


class Outputs(unittest.TestCase):
    def assert_each_invalid(self, schema, doc, mutations):
        """Each mutation of a copy of doc makes it invalid: the schema is not vacuous there."""
        for mutate in mutations:
            bad = copy.deepcopy(doc)
            mutate(bad)
            self.assertFalse(schema.is_valid(bad))

    @classmethod
    def setUpClass(cls):
        WORK.mkdir(parents=True, exist_ok=True)
        w = WORK
        cli("generate", "cylinder", "-o", w / "cylinder.off", "--resolution", 8)
        cli("generate", "components", "-o", w / "components.off", "--resolution", 8)
        cli("generate", "necked-capsule", "-o", w / "necked.off", "--resolution", 8)
        # The bundled human with the defaults.
        cli("reeb", HUMAN, "-o", w / "human-reeb.json", "--vtk-mesh", w / "human-reeb.vtp")
        cli("skeleton", HUMAN, "-o", w / "human-skeleton.json")
        cli("segment", HUMAN, "-o", w / "human.seg", "--hierarchy", w / "human-seg.json", "--vtk", w / "human-seg.vtp")
        # The optional keys: simplification, repairs, null values (unreached vertices), inside,
        # requested_segments; boundaries and several components.
        cli("reeb", w / "cylinder.off", "--simplify", "0.02", "--weld", "1e-9", "-o", w / "cylinder-reeb.json")
        cli("reeb", w / "components.off", "--field", "dijkstra", "--sources", "0", "-o", w / "components-reeb.json",
            "--vtk-mesh", w / "components-reeb.vtp")
        cli("skeleton", w / "necked.off", "--check-inside", "-o", w / "necked-skeleton.json")
        cli("skeleton", w / "components.off", "--field", "height", "--axis", "z", "--simplify", "0",
            "-o", w / "components-skeleton.json")
        cli("segment", w / "components.off", "--segments", "4", "-o", w / "components.seg",
            "--hierarchy", w / "components-seg.json", "--vtk", w / "components-seg.vtp")
        # A small distance matrix: 3 classes (one a singleton, skipped), ties, one query subset.
        ids = [str(i) for i in range(1, 9)]
        classes = ["A", "A", "B", "A", "B", "C", "B", "A"]
        rows = [",".join([i] + [str(0 if a == b else (1 + (a * b) % 3) if classes[a] == classes[b] else 2.5)
                                 for b in range(len(ids))]) for a, i in enumerate(ids)]
        (w / "distances.csv").write_text("id," + ",".join(ids) + "\n" + "\n".join(rows) + "\n")
        (w / "classes.csv").write_text("model_id,class\n" + "".join(f"{i},{c}\n" for i, c in zip(ids, classes)))
        cli("eval-retrieval", "--distances", w / "distances.csv", "--classes", w / "classes.csv", "-o", w / "eval-retrieval.json")
        cli("eval-retrieval", "--distances", w / "distances.csv", "--classes", w / "classes.csv", "--queries", "1,3",
            "-o", w / "eval-retrieval-subset.json")
        # A small shape library: a query by id (partial, with pairs) and one by a mesh file.
        library = w / "library.db"
        for f in (library, w / "library.db-wal", w / "library.db-shm"):
            f.unlink(missing_ok=True)
        cli("index", "add", library, HUMAN, SOURCE / "data" / "hand" / "hand_lowres.obj", w / "necked.off",
            SOURCE / "data" / "cube" / "cube.obj", "--class", "test")
        (w / "index-query-id.json").write_text(cli("index", "query", library, "human_man", "--json", "--partial"))
        (w / "index-query-mesh.json").write_text(cli("index", "query", library, w / "cylinder.off", "--json",
                                                     "--method", "hungarian", "--top", "0"))
        # Landmarks on two generated meshes: shape 1 a Human (precision and articulation ratio
        # defined), shape 2 a class without landmark kinds (nulls), 3.vts without a mesh.
        meshes, marks = w / "lm-meshes", w / "lm-landmarks"
        for d in (meshes, marks):
            d.mkdir(exist_ok=True)
        (meshes / "1.off").write_bytes((w / "necked.off").read_bytes())
        (meshes / "2.off").write_bytes((w / "cylinder.off").read_bytes())
        for stem, ids in (("1", (0, 5, 40, 7)), ("2", (3,))):
            words = (meshes / f"{stem}.off").read_text().split()
            points = [words[4 + 3 * v:7 + 3 * v] for v in ids]  # "OFF V F E", then x y z per vertex
            (marks / f"{stem}.vts").write_text("".join(f"{v} {' '.join(p)}\n" for v, p in zip(ids, points)))
        (marks / "3.vts").write_text("0\n")
        (marks / "kinds.csv").write_text("class_index,class_name,landmark,kind,description\n1,Human,0,tip,a\n"
                                         "1,Human,1,tip,b, with a comma\n1,Human,2,joint,c\n1,Human,3,joint,d\n")
        (w / "lm-classes.csv").write_text("model_id,class\n1,Human\n2,Cup\n3,Human\n")
        cli("eval-landmarks", "--meshes", meshes, "--landmarks", marks, "--classes", w / "lm-classes.csv",
            "--json", w / "eval-landmarks.json")
        cls.schemas = {n: validator(n) for n in ("reebgraph-1", "skeleton-1", "segmentation-1", "eval-retrieval-1",
                                                 "index-query-1", "eval-landmarks-1")}

    def check(self, schema, name):
        doc = load(name)
        errors = sorted(self.schemas[schema].iter_errors(doc), key=lambda e: list(e.absolute_path))
        self.assertEqual([], [f"{'/'.join(map(str, e.absolute_path))}: {e.message}" for e in errors[:5]], name)
        return doc

    def test_reeb_graphs(self):
        for name in ("human-reeb.json", "cylinder-reeb.json", "components-reeb.json"):
            with self.subTest(name):
                doc = self.check("reebgraph-1", name)
                self.assertEqual(doc["loops"], len(doc["arcs"]) - len(doc["nodes"]) + doc["components"])
        self.assertIn("simplification", load("cylinder-reeb.json"))
        self.assertIn("repairs", load("cylinder-reeb.json")["mesh"])
        self.assertIn("feature_points", load("human-reeb.json")["field"])
        self.assertIn(None, [n["value"] for n in load("components-reeb.json")["nodes"]])
        self.assertEqual(load("components-reeb.json")["components"], 3)

    def test_skeletons(self):
        for name in ("human-skeleton.json", "necked-skeleton.json", "components-skeleton.json"):
            with self.subTest(name):
                self.check("skeleton-1", name)
        self.assertIn("inside", load("necked-skeleton.json"))
        self.assertGreaterEqual(len(load("necked-skeleton.json")["constrictions"]), 1)
        self.assertEqual(load("components-skeleton.json")["loops"], 1)  # the torus
        self.assertGreaterEqual(len(load("human-skeleton.json")["junctions"]), 1)  # where the limbs join

    def test_skeleton_joints(self):
        """The keys the schema leaves optional for older documents are always written now."""
        for name in ("human-skeleton.json", "necked-skeleton.json", "components-skeleton.json"):
            with self.subTest(name):
                doc = load(name)
                self.assertIn("junctions", doc)
                self.assertLessEqual({"junctions", "junction_splits", "junction_share", "junction_offset"},
                                     set(doc["parameters"]))
                joints = doc["joints"]
                self.assertEqual(len(joints), len(doc["nodes"]) + len(doc["constrictions"]) + len(doc["junctions"]))
                for j in joints:
                    self.assertIn("f", j)
                    if j["kind"] in ("constriction", "junction"):  # after the nodes, at its contour
                        self.assertGreaterEqual(j["id"], len(doc["nodes"]))
                        cut = doc[j["kind"] + "s"][j[j["kind"]]]
                        self.assertTrue(j["contour"], j["id"])
                        self.assertEqual((j["arc"], j["f"], j["contour"]), (cut["arc"], cut["f"], cut["contour"]))
                    else:
                        self.assertEqual(j["node"], j["id"])  # joint i = node i
                roots = [j for j in joints if j["kind"] == "root"]
                self.assertEqual(len(roots), doc["components"])

    def test_skeleton_schema_joint_kinds(self):
        v = self.schemas["skeleton-1"]
        doc = load("human-skeleton.json")
        articulation = next(i for i, j in enumerate(doc["joints"]) if j["kind"] == "junction")
        self.assert_each_invalid(v, doc, (lambda d: d["joints"][0].update(kind="knuckle"),
                                          lambda d: d["joints"][0].pop("f"),
                                          lambda d: d["joints"][0].pop("node"),
                                          lambda d: d["joints"][articulation].pop("contour"),
                                          lambda d: d["joints"][articulation].pop("junction"),
                                          lambda d: d["junctions"][0].pop("share"),
                                          lambda d: d["junctions"][0].update(widening=1.5),
                                          lambda d: d["parameters"].pop("junction_share")))
        # A skeleton/1 written before junctions and joint kinds stays valid (and the C++ reader
        # reads it: tests/io).
        old = load("necked-skeleton.json")
        old.pop("junctions")
        for key in ("junctions", "junction_splits", "junction_share", "junction_offset", "junction_core_share",
                    "junction_widening", "junction_min_length"):
            old["parameters"].pop(key)
        for j in old["joints"]:
            for key in ("kind", "f", "arc", "contour", "closed", "junction"):
                j.pop(key, None)
        self.assertEqual([], [e.message for e in v.iter_errors(old)])

    def test_constriction_keys(self):
        """min_rise, taper_prominence, fine_curvature_radius, the constrictions' fine and the
        features field's refine: always written now, optional in the schemas for older documents."""
        new = {"min_rise", "taper_prominence", "fine_curvature_radius"}
        for name in ("human-skeleton.json", "necked-skeleton.json", "components-skeleton.json"):
            with self.subTest(name):
                doc = load(name)
                self.assertLessEqual(new, set(doc["parameters"]))
                self.assertTrue(all(isinstance(k["fine"], bool) for k in doc["constrictions"]))
        for name in ("human-seg.json", "components-seg.json"):
            with self.subTest(name):
                self.assertLessEqual(new, set(load(name)["skeleton"]))
        for name in ("human-reeb.json", "human-skeleton.json", "human-seg.json", "necked-skeleton.json"):
            with self.subTest(name):
                self.assertIs(load(name)["field"]["parameters"]["refine"], True)
        self.assertNotIn("refine", load("components-skeleton.json")["field"]["parameters"])  # a height field
        v = self.schemas["skeleton-1"]
        doc = load("necked-skeleton.json")
        self.assertTrue(doc["constrictions"])
        self.assert_each_invalid(v, doc, (lambda d: d["parameters"].pop("min_rise"),
                                          lambda d: d["parameters"].pop("fine_curvature_radius"),
                                          lambda d: d["parameters"].update(taper_prominence="high"),
                                          lambda d: d["constrictions"][0].update(fine=1),
                                          lambda d: d["field"]["parameters"].update(refine="yes")))
        old = copy.deepcopy(doc)
        for key in new:
            old["parameters"].pop(key)
        for k in old["constrictions"]:
            k.pop("fine")
        old["field"]["parameters"].pop("refine")
        self.assertEqual([], [e.message for e in v.iter_errors(old)])
        seg = load("human-seg.json")
        for key in new:
            seg["skeleton"].pop(key)
        seg["field"]["parameters"].pop("refine")
        self.assertEqual([], [e.message for e in self.schemas["segmentation-1"].iter_errors(seg)])
        bad = load("human-seg.json")
        bad["skeleton"].pop("taper_prominence")
        self.assertFalse(self.schemas["segmentation-1"].is_valid(bad))

    def test_junction_flare_keys(self):
        """junction_core_share, junction_widening, junction_min_length and the constrictions' neck:
        always written now, optional in the schemas for older documents (the three together)."""
        new = {"junction_core_share", "junction_widening", "junction_min_length"}
        for name in ("human-skeleton.json", "necked-skeleton.json", "components-skeleton.json"):
            with self.subTest(name):
                doc = load(name)
                self.assertLessEqual(new, set(doc["parameters"]))
                p = doc["parameters"]
                self.assertEqual((p["junction_core_share"], p["junction_widening"], p["junction_min_length"]),
                                 (1 / 3, 2.5, 0.0))  # JunctionParams' defaults
                self.assertTrue(all(isinstance(k["neck"], bool) for k in doc["constrictions"]))
        for name in ("human-seg.json", "components-seg.json"):
            with self.subTest(name):
                self.assertLessEqual(new, set(load(name)["skeleton"]))
        v = self.schemas["skeleton-1"]
        doc = load("necked-skeleton.json")
        self.assertTrue(doc["constrictions"])
        self.assert_each_invalid(v, doc, (lambda d: d["parameters"].pop("junction_widening"),
                                          lambda d: d["parameters"].pop("junction_core_share"),
                                          lambda d: d["parameters"].update(junction_min_length="long"),
                                          lambda d: d["constrictions"][0].update(neck=0),
                                          lambda d: d["constrictions"][0].update(necked=True)))
        old = copy.deepcopy(doc)
        for key in new:
            old["parameters"].pop(key)
        for k in old["constrictions"]:
            k.pop("neck")
        self.assertEqual([], [e.message for e in v.iter_errors(old)])
        seg = load("human-seg.json")
        for key in new:
            seg["skeleton"].pop(key)
        self.assertEqual([], [e.message for e in self.schemas["segmentation-1"].iter_errors(seg)])
        bad = load("human-seg.json")
        bad["skeleton"].pop("junction_min_length")
        self.assertFalse(self.schemas["segmentation-1"].is_valid(bad))

    def test_segmentations(self):
        for name in ("human-seg.json", "components-seg.json"):
            with self.subTest(name):
                self.check("segmentation-1", name)
        self.assertEqual(load("components-seg.json")["requested_segments"], 4)

    def test_eval_retrieval(self):
        for name in ("eval-retrieval.json", "eval-retrieval-subset.json"):
            with self.subTest(name):
                self.check("eval-retrieval-1", name)
        doc = load("eval-retrieval.json")
        self.assertEqual(doc["skipped_queries"], ["6"])
        self.assertIsNone(doc["classes"][2]["nn"])  # the singleton class: no query scored
        self.assertEqual(load("eval-retrieval-subset.json")["queries"], 2)
        v = self.schemas["eval-retrieval-1"]
        self.assert_each_invalid(v, doc, (lambda d: d["overall"].update(nn=1.5),
                                          lambda d: d["per_query"][0].pop("dcg"),
                                          lambda d: d.update(format="reebshape.eval-retrieval/2"),
                                          lambda d: d["classes"][0].update(colour=1)))

    def test_eval_landmarks(self):
        doc = self.check("eval-landmarks-1", "eval-landmarks.json")
        self.assertEqual([x["id"] for x in doc["shapes"]], ["1", "2"])
        self.assertEqual(doc["shapes_without_mesh"], 1)
        self.assertEqual(doc["classes"][0]["class_articulations"], 13)  # Human, from the landmarks' README
        self.assertTrue(doc["classes"][0]["precision_counts"])
        self.assertIsNone(doc["classes"][1]["tip_recall"])  # Cup: no landmark kinds
        self.assertEqual(doc["shapes"][0]["tips"][1]["description"], "b, with a comma")
        v = self.schemas["eval-landmarks-1"]
        self.assert_each_invalid(v, doc, (lambda d: d["overall"]["micro"].update(tip_recall=1.5),
                                          lambda d: d["shapes"][0]["joints"][0].pop("found"),
                                          lambda d: d["shapes"][0]["joints"][0].update(nearest_kind="node"),
                                          lambda d: d.update(format="reebshape.eval-landmarks/2"),
                                          lambda d: d["classes"][0].pop("class"),
                                          lambda d: d["classes"][0].update(colour=1)))

    def test_index_query(self):
        for name in ("index-query-id.json", "index-query-mesh.json"):
            with self.subTest(name):
                self.check("index-query-1", name)
        by_id = load("index-query-id.json")
        self.assertTrue(by_id["query"]["in_library"])
        self.assertEqual(len(by_id["results"]), 3)  # the library less the query
        self.assertTrue(all(r["pairs"] for r in by_id["results"]))
        self.assertEqual(len(load("index-query-mesh.json")["results"]), 4)
        v = self.schemas["index-query-1"]
        self.assert_each_invalid(v, by_id, (lambda d: d["results"][0].update(distance=-1),
                                            lambda d: d["results"][0]["pairs"][0].pop("target_chart"),
                                            lambda d: d.update(method="mcs"),
                                            lambda d: d["query"].update(extra=1)))

    def test_schemas_reject_what_the_format_forbids(self):
        """The schemas are not vacuous: a wrong node type, a missing key, an extra key fail."""
        v = self.schemas["reebgraph-1"]
        doc = load("human-reeb.json")
        self.assert_each_invalid(v, doc, (lambda d: d["nodes"][0].update(type="peak"),
                                          lambda d: d["arcs"][0].pop("from"),
                                          lambda d: d["arcs"][0].update(colour=1),
                                          lambda d: d.update(format="reebshape.reebgraph/2"),
                                          lambda d: d["nodes"][0].update(position=[0, 0]),
                                          lambda d: d["field"].update(range=[0])))
        bad = load("human-seg.json")
        bad["segments"][0]["parent"] = -2
        self.assertFalse(self.schemas["segmentation-1"].is_valid(bad))

    def vtp(self, name):
        root = ET.parse(WORK / name).getroot()
        self.assertEqual(root.tag, "VTKFile")
        self.assertEqual(root.get("type"), "PolyData")
        piece = root.find("PolyData/Piece")
        n, m = int(piece.get("NumberOfPoints")), int(piece.get("NumberOfPolys"))

        def values(array):
            return array.text.split() if array.text else []

        points = piece.find("Points/DataArray")
        self.assertEqual(points.get("NumberOfComponents"), "3")
        self.assertEqual(len(values(points)), 3 * n)
        polys = {a.get("Name"): values(a) for a in piece.findall("Polys/DataArray")}
        self.assertEqual(len(polys["connectivity"]), 3 * m)
        self.assertEqual([int(x) for x in polys["offsets"]], [3 * (t + 1) for t in range(m)])
        self.assertLess(max(int(x) for x in polys["connectivity"]), n)
        arrays = {}
        for section, count in (("PointData", n), ("CellData", m)):
            for a in piece.findall(f"{section}/DataArray"):
                vals = values(a)
                self.assertEqual(len(vals), count, a.get("Name"))
                cast = float if a.get("type") == "Float64" else int
                arrays[(section, a.get("Name"))] = [cast(x) for x in vals]
        return n, m, arrays

    def test_reeb_vtk_mesh(self):
        for stem in ("human", "components"):
            with self.subTest(stem):
                doc = load(f"{stem}-reeb.json")
                n, m, arrays = self.vtp(f"{stem}-reeb.vtp")
                self.assertEqual((n, m), (doc["mesh"]["vertices"], doc["mesh"]["faces"]))
                cell_arc, vertex_arc = arrays[("CellData", "arc")], arrays[("PointData", "arc")]
                self.assertLessEqual(set(cell_arc), set(range(-1, len(doc["arcs"]))))
                for arc in doc["arcs"]:  # the vertices of an arc's interior are those labelled with it
                    self.assertEqual(vertex_arc.count(arc["id"]), arc["vertex_count"])
                vertex_node = arrays[("PointData", "node")]
                node_vertices = {nd["vertex"] for nd in doc["nodes"]}
                self.assertEqual({v for v, nd in enumerate(vertex_node) if nd >= 0}, node_vertices)
                for v in node_vertices:
                    self.assertEqual(doc["nodes"][vertex_node[v]]["vertex"], v)
                    self.assertEqual(vertex_arc[v], -1)
                f = arrays[("PointData", "f")]
                for node in doc["nodes"]:
                    self.assertEqual(f[node["vertex"]], node["value"] if node["value"] is not None else 1.7976931348623157e308)

    def test_segment_vtk_mesh(self):
        for stem in ("human", "components"):
            with self.subTest(stem):
                doc = load(f"{stem}-seg.json")
                n, m, arrays = self.vtp(f"{stem}-seg.vtp")
                self.assertEqual(m, doc["mesh"]["faces"])
                for level in doc["levels"]:
                    labels = arrays[("CellData", f"level_{level['level']}")]
                    self.assertEqual(set(labels), set(range(len(level["segments"]))))
                with open(WORK / f"{stem}.seg") as f:
                    written = [int(x) for x in f.read().split()]
                if len(written) == m:  # one label per triangle (no polygons in the file)
                    self.assertEqual(arrays[("CellData", "segment")], written)
                self.assertIn(("PointData", "f"), arrays)
                self.assertIn(("CellData", "arc"), arrays)


if __name__ == "__main__":
    unittest.main(verbosity=2)
