"""The Python side of the overhead benchmark (bench/run_python.sh).

  python_overhead.py pipeline MESH [--runs N] [--warmup W]
      rs.skeleton(m) (run_pipeline up to the skeleton with the library's defaults, as
      bench_python_overhead times it in C++), timed with time.perf_counter around the call;
      prints "python <wall s> <process CPU s> <the pipeline's own seconds.total>" per measured
      run (wall minus the last is what the binding adds around the library's work).
  python_overhead.py summary FILE
      The markdown table of the lines both programs printed (medians per side).
  python_overhead.py arrays
      The time to get Mesh.vertices / Mesh.faces as numpy arrays against the mesh's size (a view:
      constant) and np.array(m.vertices) (a copy: linear), and np.shares_memory; a markdown table.
"""

import argparse
import statistics
import sys
import time
import timeit

import numpy as np

import reebshape as rs


def pipeline(args):
    m = rs.read_mesh(args.mesh)
    for r in range(args.warmup + args.runs):
        cpu = time.process_time()
        start = time.perf_counter()
        s = rs.skeleton(m)
        seconds = time.perf_counter() - start
        cpu = time.process_time() - cpu
        assert len(s.joints) > 0
        if r >= args.warmup:
            print(f"python {seconds:.6f} {cpu:.6f} {s.seconds['total']:.6f}", flush=True)
        del s  # freed outside the timing, as the C++ loop frees its result after the clock stops


def summary(args):
    rows = {"cpp": [], "python": []}
    for line in open(args.file):
        side, wall, cpu, inner = line.split()
        rows[side].append((float(wall), float(cpu), float(wall) - float(inner)))
    med = {k: [statistics.median(r[i] for r in v) for i in range(3)] for k, v in rows.items()}
    names = {"cpp": "C++ `run_pipeline(mesh, PipelineParams{}, Stage::skeleton)`", "python": "Python `rs.skeleton(m)`"}
    print("| call | runs | wall, median (s) | wall, min..max (s) | CPU, median (s) | outside the pipeline's clock, median |")
    print("|---|---:|---:|---:|---:|---:|")
    for k in ("cpp", "python"):
        w = [r[0] for r in rows[k]]
        print(f"| {names[k]} | {len(w)} | {med[k][0]:.3f} | {min(w):.3f}..{max(w):.3f} | {med[k][1]:.3f} | "
              f"{1e3 * med[k][2]:.3f} ms |")
    c, p = med["cpp"], med["python"]
    print()
    print(f"Python over C++ (median against median): wall {100 * (p[0] - c[0]) / c[0]:+.1f} %, "
          f"CPU {100 * (p[1] - c[1]) / c[1]:+.1f} %; what the binding adds around the pipeline: "
          f"{1e3 * (p[2] - c[2]):.3f} ms per call ({100 * (p[2] - c[2]) / c[0]:.3f} % of the C++ call)")


def arrays(_):
    print("| vertices | faces | `m.vertices` | `m.faces` | `np.array(m.vertices)` (copy) | shares memory |")
    print("|---:|---:|---:|---:|---:|:---:|")
    rng = np.random.default_rng(1)
    for n in (10**3, 10**5, 10**6, 10**7):
        V = rng.random((n, 3))
        F = rng.integers(0, n, size=(n, 3), dtype=np.uint32)
        m = rs.Mesh(V, F)
        reps = 20000
        tv = min(timeit.repeat(lambda: m.vertices, number=reps, repeat=5)) / reps
        tf = min(timeit.repeat(lambda: m.faces, number=reps, repeat=5)) / reps
        tc = min(timeit.repeat(lambda: np.array(m.vertices), number=3, repeat=3)) / 3
        shared = (np.shares_memory(m.vertices, m.vertices) and np.shares_memory(m.faces, m.faces)
                  and not m.vertices.flags.owndata and m.vertices.base is m)
        print(f"| {n:,} | {n:,} | {tv * 1e6:.2f} µs | {tf * 1e6:.2f} µs | {tc * 1e3:.2f} ms | "
              f"{'yes' if shared else 'NO'} |")


def main():
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="what", required=True)
    q = sub.add_parser("pipeline")
    q.add_argument("mesh")
    q.add_argument("--runs", type=int, default=5)
    q.add_argument("--warmup", type=int, default=1)
    q = sub.add_parser("summary")
    q.add_argument("file")
    sub.add_parser("arrays")
    args = p.parse_args()
    {"pipeline": pipeline, "summary": summary, "arrays": arrays}[args.what](args)


if __name__ == "__main__":
    sys.exit(main())
