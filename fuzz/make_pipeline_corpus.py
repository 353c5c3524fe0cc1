#!/usr/bin/env python3
"""Writes the seeds of fuzz_pipeline (fuzz/corpus/pipeline/) in its byte format (see fuzz_pipeline.cpp).

Usage: fuzz/make_pipeline_corpus.py [OUT_DIR]
"""
import os
import sys

FIELDS = ["features", "height", "geodesic", "dijkstra", "integral", "gaussian", "mean", "curvature-index", "given"]
SCALES = [1, 1e-30, 1e30, 1e-8, 1e8, 1e-150, 1e150, 1e-300]


def g(x):
    """The grid byte of coordinate x (a multiple of 1/8 in [-16, 16))."""
    v = round(x * 8)
    assert -128 <= v <= 127, x
    return v & 0xFF


def seed(field="features", scale=0, offset=0, flags=0b00001111, knobs=0b01, choice=0, vertices=(), faces=(),
         quads=False, skeleton=0):
    """Bytes of one input. vertices: tuples (op, a, b, c) of raw bytes, or (x, y, z) grid points."""
    out = bytearray([FIELDS.index(field), scale | (offset << 3), flags | (0x80 if quads else 0), knobs, choice,
                     skeleton, (len(vertices) - 1) % 64])
    for v in vertices:
        if len(v) == 3:
            out += bytes([0, g(v[0]), g(v[1]), g(v[2])])
        else:
            out += bytes(v)
    for f in faces:
        out += bytes(f)
    return bytes(out)


def shape(k, edits=(), field="features", scale=0, offset=0, flags=0b00001111, knobs=0b01, choice=0, skeleton=0):
    """Bytes of base shape k (0..7) damaged by edit records (op, a, b, c)."""
    out = bytearray([FIELDS.index(field), scale | (offset << 3), flags, knobs, choice, skeleton, 192 + k])
    for e in edits:
        out += bytes(e)
    return bytes(out)


def tetrahedron():
    return [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)], [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def octahedron():
    v = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
    f = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
    return v, f


def cube_quads():
    v = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    f = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    return v, f


def tube(k=6, rings=5):
    """An open cylinder: boundaries, a long arc with contours."""
    import math
    v = [(math.cos(2 * math.pi * i / k) * 1.5, math.sin(2 * math.pi * i / k) * 1.5, r * 1.0)
         for r in range(rings) for i in range(k)]
    f = []
    for r in range(rings - 1):
        for i in range(k):
            a, b = r * k + i, r * k + (i + 1) % k
            f += [(a, b, b + k), (a, b + k, a + k)]
    return v, f


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "corpus", "pipeline")
    os.makedirs(out_dir, exist_ok=True)
    tv, tf = tetrahedron()
    ov, of = octahedron()
    cv, cf = cube_quads()
    uv, uf = tube()
    seeds = {
        "tetrahedron_features": seed(vertices=tv, faces=tf),
        "octahedron_height": seed("height", choice=2, vertices=ov, faces=of),
        "octahedron_geodesic_tiny": seed("geodesic", scale=1, vertices=ov, faces=of),
        "octahedron_dijkstra_huge": seed("dijkstra", scale=2, choice=0x83, vertices=ov, faces=of),
        "tube_integral": seed("integral", choice=1, vertices=uv, faces=uf, knobs=0b0101),
        "tube_features_far": seed(vertices=uv, faces=uf, offset=3),
        "cube_quads_segments": seed(vertices=cv, faces=cf, quads=True, knobs=0b1001),
        "cube_curvature_index": seed("curvature-index", vertices=cv, faces=cf, quads=True),
        # Degenerate: every face 0 0 0; repeated ids; a sliver and a zero-area face; a non-manifold fan
        # of three triangles on one edge; two components one of which is 1e-25 times the other.
        "all_faces_000": seed(vertices=tv, faces=[(0, 0, 0)] * 4),
        "repeated_ids": seed(vertices=tv, faces=[(0, 1, 1), (2, 2, 3), (0, 1, 2)]),
        "sliver_and_flat": seed(vertices=tv + [(6, 1, 2, 3), (5, 0, 1, 128)],
                                faces=tf + [(0, 1, 4), (0, 1, 5), (4, 5, 2)]),
        "nonmanifold_fan": seed("height", vertices=[(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1)],
                                faces=[(0, 1, 2), (1, 0, 3), (0, 1, 4)]),
        "tiny_component": seed(vertices=tv + [(0x10, g(0), g(0), g(0)), (0x10, g(1), g(0), g(0)),
                                              (0x10, g(0), g(1), g(0)), (0x10, g(0), g(0), g(1))],
                               faces=tf + [(a + 4, b + 4, c + 4) for a, b, c in tf]),
        "collinear_mean": seed("mean", vertices=[(0, 0, 0), (1, 0, 0), (2, 0, 0), (5, 0, 1, 128)],
                               faces=[(0, 1, 2), (0, 2, 3), (1, 2, 3)]),
        "octahedron_gaussian_subnormal": seed("gaussian", scale=7, vertices=ov, faces=of),
        "tube_given_plateaus": seed("given", choice=3, vertices=uv, faces=uf),
        "octahedron_given_overflow": seed("given", choice=8, vertices=ov, faces=of),
        # The base shapes whole, then damaged: welds, moved vertices, changed corners, holes, duplicates.
        "shape0_necked_capsule": shape(0),
        "shape0_perimeter_every_vertex": shape(0, skeleton=0b1010),
        "shape7_area_32_samples": shape(7, skeleton=0b11100111),
        "shape1_torus_height": shape(1, field="height", choice=2),
        "shape2_tiny_component": shape(2),
        "shape3_genus2_integral": shape(3, field="integral", choice=3),
        "shape4_cylinder_geodesic": shape(4, field="geodesic", choice=0x85),
        "shape5_mobius": shape(5),
        "shape6_nonmanifold_dijkstra": shape(6, field="dijkstra"),
        "shape7_crossing_capsules": shape(7, knobs=0b0101),
        "shape0_welded": shape(0, [(1, 10, 11, 0), (1, 20, 26, 0), (0, 30, 40, 200), (8, 31, 5, 7)]),
        "shape0_corners_holes": shape(0, [(2, 5, 0, 40), (2, 60, 1, 60), (4, 7, 0, 0), (4, 100, 0, 0),
                                          (3, 1, 2, 50), (5, 9, 0, 1), (5, 9, 0, 0)]),
        "shape1_collapsed_far": shape(1, [(24, 3, 0, 4), (24, 5, 0, 6), (16, 7, 9, 9)], offset=3),
        "shape0_given": shape(0, field="given", choice=5),
        "shape7_huge_segments": shape(7, [(0, 12, 100, 100), (1, 0, 55, 0)], scale=2, knobs=0b1101),
    }
    for name, data in seeds.items():
        with open(os.path.join(out_dir, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()
