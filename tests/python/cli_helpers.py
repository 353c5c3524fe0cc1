"""What the Python tests share: where the sources and the CLI are, and running the CLI."""

import os
import pathlib
import subprocess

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
