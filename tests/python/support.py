"""Paths and helpers shared by the Python tests (ctest sets the environment)."""
import os
import subprocess
import tempfile

SOURCE_DIR = os.environ.get("DESIGN_SOURCE_DIR", os.path.abspath(os.path.join(
    os.path.dirname(__file__), "..", "..")))
BINARY_DIR = os.environ.get("DESIGN_BINARY_DIR", os.path.join(SOURCE_DIR, "build"))
CLI = os.path.join(BINARY_DIR, "studies", "design")


def study(*parts):
    return os.path.join(SOURCE_DIR, "studies", *parts)


def run_cli(study_file, out_dir):
    """Runs the C++ command-line program on a study (no plots) and returns results.json."""
    import json
    subprocess.run([CLI, "run", study_file, "--out", out_dir, "--no-plots"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out_dir, "results.json"), encoding="utf-8") as f:
        return json.load(f)


def temp_dir(test):
    d = tempfile.TemporaryDirectory(prefix="design_py_")
    test.addCleanup(d.cleanup)
    return d.name
