"""design: robust design of actively controlled drivelines on magnetic bearings, from Python.

The compiled part (design._design, pybind11) binds the C++ library; this file adds typed study
results (results.json as a dict, CSV tables as NumPy arrays) and re-exports everything.

    import design
    d = design.Driveline.from_toml("studies/drivelines/ah64_config1.toml")
    c = d.campbell(np.linspace(0, 600, 61))          # rad/s
    r = design.run_study("studies/laminate/fmc_table_5_1.toml", "out")
    r.results["..."], r.tables["..."]["column"]

Units are SI everywhere (rad/s, N m, rad, K); study files keep their own units.
Bad input raises design.InputError (a ValueError) with the C++ message (file:line:column for
study files).
"""

import json
import os

import numpy as np

from ._design import *  # noqa: F401,F403
from ._design import InputError, _run_study
from . import ross  # noqa: F401

__all__ = [name for name in dir() if not name.startswith("_")]


class Table:
    """A CSV table of a study's output: columns by name over one 2-D float array.

    ``table.data`` is the (rows x columns) array; ``table["speed_rad_s"]`` is a column, a view
    into ``data`` (no copy). ``comment`` holds the table's leading ``#`` lines.
    """

    def __init__(self, path):
        self.path = path
        comment, header = [], None
        with open(path, encoding="utf-8") as f:
            for line in f:
                if line.startswith("#"):
                    comment.append(line[1:].strip())
                    continue
                header = line.strip()
                break
            body = f.read()
        self.comment = "\n".join(comment)
        self.columns = header.split(",") if header else []
        rows = [r for r in body.splitlines() if r.strip()]
        if rows:
            self.data = np.array(
                [[float(v) for v in r.split(",")] for r in rows], dtype=float
            ).reshape(len(rows), len(self.columns))
        else:
            self.data = np.empty((0, len(self.columns)))

    def __getitem__(self, column):
        try:
            return self.data[:, self.columns.index(column)]
        except ValueError:
            raise KeyError(f"{self.path}: no column {column!r}; columns: {self.columns}") from None

    def __len__(self):
        return self.data.shape[0]

    def __repr__(self):
        return f"<Table {os.path.basename(self.path)}: {len(self)} rows x {self.columns}>"


class StudyResults:
    """What a study run wrote: ``results`` (results.json as a dict), ``tables`` (CSV name without
    extension -> Table), ``complete``, ``message``, ``out_dir``, ``wall_time_s``."""

    def __init__(self, report, out_dir):
        self.complete = report["complete"]
        self.message = report["message"]
        self.wall_time_s = report["wall_time_s"]
        self.out_dir = out_dir
        path = report["results_json"] or os.path.join(out_dir, "results.json")
        self.results = {}
        if os.path.exists(path):
            with open(path, encoding="utf-8") as f:
                self.results = json.load(f)
        self.tables = {}
        for name in sorted(os.listdir(out_dir)):
            if name.endswith(".csv"):
                self.tables[name[:-4]] = Table(os.path.join(out_dir, name))

    def __repr__(self):
        return (f"<StudyResults {self.out_dir}: {'complete' if self.complete else 'partial'}, "
                f"tables {sorted(self.tables)}>")


def run_study(path, out_dir, threads=1, plots=False, resume=False):
    """Validates and runs a study file into ``out_dir`` (as ``design run``) and returns its
    StudyResults. The GIL is released while it runs; Ctrl-C stops it like SIGINT stops the CLI
    (the journals are kept: run again with resume=True) and raises KeyboardInterrupt."""
    report = _run_study(str(path), str(out_dir), threads=threads, plots=plots, resume=resume)
    return StudyResults(report, str(out_dir))
