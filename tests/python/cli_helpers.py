"""What the Python tests share: where the sources and the CLI are, running the CLI, and the check
that a binding releases the GIL."""

import os
import pathlib
import subprocess
import threading
import time

SOURCE = pathlib.Path(os.environ.get("REEBSHAPE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("REEBSHAPE_CLI", str(SOURCE / "build" / "reebshape"))


def cli(*args, expect=0):
    r = subprocess.run([CLI, "-q", *map(str, args)], capture_output=True, text=True)
    assert r.returncode == expect, r.stderr
    return r


def cli_error(*args):
    """The CLI's one-line message for bad input (exit 2), without the "reebshape: " prefix."""
    line = cli(*args, expect=2).stderr.strip()
    assert "\n" not in line and line.startswith("reebshape: ")
    return line[len("reebshape: "):]


def assert_releases_gil(call):
    """Runs call() on a thread while this one ticks every millisecond: with the GIL held for the
    whole call this thread could not run at all meanwhile."""
    done = threading.Event()
    ticks = 0

    def work():
        call()
        done.set()

    t = threading.Thread(target=work)
    start = time.perf_counter()
    t.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    elapsed = time.perf_counter() - start
    assert elapsed < 0.05 or ticks >= 10, (ticks, elapsed)
