"""Readers for kelp run output: results.h5, <stem>_tip.csv and gauge CSVs.

Every user-facing failure (missing file, malformed file, missing column or dataset)
raises :class:`PostError` with a one-line message naming the file and the item; the
command line turns it into ``kelp-post: error: ...`` and exit status 2.
"""

import csv
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

RESULTS_FILE = "results.h5"
STEM_DATASETS = ("time", "nodes", "position", "quaternion", "velocity",
                 "angular_velocity", "force", "torque")
STEM_ATTRS = ("segments", "length", "diameter", "youngs_modulus", "density")


class PostError(Exception):
    """A user error (bad input file, column, option); reported without a traceback."""


# ---------------------------------------------------------------------------- CSV
@dataclass
class Table:
    """Named float columns read from one CSV file (or derived from results.h5)."""
    source: str
    columns: dict
    derived: bool = False  # derived from results.h5: takes precedence over CSV columns

    def names(self):
        return list(self.columns)

    def has(self, name):
        return self._key(name) is not None

    def _key(self, name):
        if name in self.columns:
            return name
        lower = [k for k in self.columns if k.lower() == name.lower()]
        return lower[0] if len(lower) == 1 else None

    def get(self, name):
        key = self._key(name)
        if key is None:
            raise PostError(f"column '{name}' not found in {self.source} "
                            f"(available: {', '.join(self.columns)})")
        return self.columns[key]

    @property
    def time(self):
        return self.get("time_s")


def read_csv(path):
    """Read a numeric CSV with one header line of column names into a Table."""
    path = Path(path)
    if not path.exists():
        raise PostError(f"no such file: {path}")
    if path.is_dir():
        raise PostError(f"{path} is a directory, expected a CSV file")
    try:
        with open(path, newline="") as f:
            header = next(csv.reader(f), None)
            if not header or not any(h.strip() for h in header):
                raise PostError(f"{path}: empty CSV, expected a header line of column names")
            names = [h.strip() for h in header]
            data = np.loadtxt(f, delimiter=",", ndmin=2)
    except (ValueError, UnicodeDecodeError) as exc:
        raise PostError(f"{path}: malformed CSV ({exc})") from None
    except OSError as exc:
        raise PostError(f"cannot read {path}: {exc.strerror or exc}") from None
    if data.size == 0:
        raise PostError(f"{path}: CSV has a header but no data rows")
    if data.shape[1] != len(names):
        raise PostError(f"{path}: {len(names)} column names but {data.shape[1]} values per row")
    return Table(str(path), {n: data[:, i].astype(float) for i, n in enumerate(names)})


def write_csv(path, names, rows):
    """Write rows (sequences of values) under a header of names."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for r in rows:
            w.writerow(r)


# ------------------------------------------------------------------------ HDF5 run
@dataclass
class Stem:
    """One stem of a run: attributes and float64 datasets (world frame, SI)."""
    name: str
    source: str
    attrs: dict
    data: dict = field(default_factory=dict)

    def __getattr__(self, item):  # stem.nodes, stem.time, ...
        if item in ("name", "source", "attrs", "data"):
            raise AttributeError(item)
        if item in STEM_DATASETS:
            return self.require(item)
        raise AttributeError(item)

    def require(self, dataset):
        if dataset not in self.data:
            raise PostError(f"{self.source}: dataset /stems/{self.name}/{dataset} missing")
        return self.data[dataset]

    def attr(self, name):
        if name not in self.attrs:
            raise PostError(f"{self.source}: attribute '{name}' missing on /stems/{self.name}")
        return self.attrs[name]


@dataclass
class Run:
    """A run directory: root attributes and stems of results.h5."""
    directory: Path
    h5path: Path
    attrs: dict
    stems: dict  # name -> Stem, in file order

    def stem(self, name=None):
        """The stem called name; without a name the only (or first) stem."""
        if not self.stems:
            raise PostError(f"{self.h5path}: no stems in /stems")
        if name is None:
            return next(iter(self.stems.values()))
        if name not in self.stems:
            raise PostError(f"stem '{name}' not found in {self.h5path} "
                            f"(stems: {', '.join(self.stems)})")
        return self.stems[name]


def run_paths(path):
    """(run directory, results.h5 path) for a run directory or a results.h5 file."""
    path = Path(path)
    if path.is_dir():
        return path, path / RESULTS_FILE
    if path.suffix in (".h5", ".hdf5"):
        return path.parent, path
    return path, path / RESULTS_FILE


def _text(value):
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray) and value.size == 1:
        return _text(value.item())
    if isinstance(value, np.generic):
        return value.item()
    return value


def load_run(path):
    """Read a run directory (or results.h5 file) completely into memory."""
    import h5py  # local import: CSV-only commands work without it

    directory, h5path = run_paths(path)
    if not Path(path).exists():
        raise PostError(f"no such file or directory: {path}")
    if not h5path.is_file():
        raise PostError(f"{RESULTS_FILE} not found: {h5path}")
    try:
        with h5py.File(h5path, "r") as f:
            attrs = {k: _text(v) for k, v in f.attrs.items()}
            if "stems" not in f or not isinstance(f["stems"], h5py.Group):
                raise PostError(f"{h5path}: no /stems group")
            stems = {}
            for name, g in f["stems"].items():
                if not isinstance(g, h5py.Group):
                    continue
                stem = Stem(name, str(h5path), {k: _text(v) for k, v in g.attrs.items()})
                for ds in STEM_DATASETS:
                    if ds in g:
                        stem.data[ds] = np.asarray(g[ds][...], dtype=float)
                _check_shapes(stem)
                stems[name] = stem
    except OSError as exc:
        raise PostError(f"cannot read HDF5 file {h5path}: {exc}") from None
    return Run(directory, h5path, attrs, stems)


def _check_shapes(stem):
    t = stem.require("time")
    if t.ndim != 1 or t.size == 0:
        raise PostError(f"{stem.source}: /stems/{stem.name}/time must be a non-empty 1-D dataset")
    nt = t.size
    n = stem.attrs.get("segments")
    for ds, arr in stem.data.items():
        if ds == "time":
            continue
        width = 4 if ds == "quaternion" else 3
        nseg = None if n is None else int(n) + (1 if ds == "nodes" else 0)
        if (arr.ndim != 3 or arr.shape[0] != nt or arr.shape[2] != width
                or (nseg is not None and arr.shape[1] != nseg)):
            expect = f"({nt}, {nseg if nseg is not None else '*'}, {width})"
            raise PostError(f"{stem.source}: /stems/{stem.name}/{ds} has shape {arr.shape}, "
                            f"expected {expect}")


# ------------------------------------------------------- series from any source
def stem_table(stem):
    """Series derived from results.h5 for one stem (tip position/displacement, total force)."""
    cols = {"time_s": stem.time}
    if "nodes" in stem.data:
        tip = stem.nodes[:, -1, :]
        for i, ax in enumerate("xyz"):
            cols[f"tip_{ax}_m"] = tip[:, i]
        for i, ax in enumerate("xyz"):
            cols[f"tip_d{ax}_m"] = tip[:, i] - tip[0, i]
    if "force" in stem.data:
        for i, ax in enumerate("xyz"):
            cols[f"force_{ax}_N"] = stem.force[:, :, i].sum(axis=1)
    return Table(f"{stem.source} (stem '{stem.name}')", cols, derived=True)


class Source:
    """Where time series come from: one CSV file, or a run directory (results.h5 derived
    series of one stem, the stem's tip CSV and every other CSV in the directory)."""

    def __init__(self, path, stem=None):
        self.path = Path(path)
        if not self.path.exists():
            raise PostError(f"no such file or directory: {path}")
        self.tables = []
        if self.path.is_file() and self.path.suffix.lower() == ".csv":
            self.directory = self.path.parent
            self.tables.append(read_csv(self.path))
            return
        self.directory, h5path = run_paths(self.path)
        stem_name = stem
        if h5path.is_file():
            run = load_run(self.path)
            s = run.stem(stem)
            stem_name = s.name
            self.tables.append(stem_table(s))
        elif not self.path.is_dir():
            raise PostError(f"{path}: not a CSV file, results.h5 or run directory")
        csvs = sorted(self.directory.glob("*.csv"))
        tips = [p for p in csvs if p.name.endswith("_tip.csv")]
        others = [p for p in csvs if not p.name.endswith("_tip.csv")]
        if stem_name is not None:
            tips = [p for p in tips if p.name == f"{stem_name}_tip.csv"]
        elif tips:
            tips = tips[:1]
        for p in tips + others:
            try:
                self.tables.append(read_csv(p))
            except PostError:
                continue  # unrelated or broken CSVs in a run directory are skipped
        if not self.tables:
            raise PostError(f"{path}: no {RESULTS_FILE} and no CSV files")

    def series(self, column):
        """(time, values) of a column; an error names the column and what is available."""
        hits = [t for t in self.tables if t.has(column)]
        if not hits:
            avail = sorted({n for t in self.tables for n in t.names() if n != "time_s"})
            raise PostError(f"column '{column}' not found in {self.path} "
                            f"(available: {', '.join(avail)})")
        if len(hits) > 1 and not hits[0].derived:
            raise PostError(f"column '{column}' is ambiguous in {self.path}: found in "
                            f"{', '.join(t.source for t in hits)}; pass that CSV file instead")
        table = hits[0]
        if not table.has("time_s"):
            raise PostError(f"column 'time_s' not found in {table.source}")
        return table.time, table.get(column)


def gauge_path(run_dir, name):
    """RUN_DIR/gauge_<name>.csv, which must exist."""
    path = Path(run_dir) / f"gauge_{name}.csv"
    if not path.is_file():
        have = sorted(p.name[6:-4] for p in Path(run_dir).glob("gauge_*.csv"))
        raise PostError(f"gauge '{name}' not found: {path} (gauges there: "
                        f"{', '.join(have) or 'none'})")
    return path


def output_dir(args_out, source_path):
    """The --out directory, else the run directory (or the directory of a file)."""
    if args_out:
        out = Path(args_out)
    else:
        p = Path(source_path)
        out = p if p.is_dir() else p.parent
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as exc:
        raise PostError(f"cannot create output directory {out}: {exc.strerror or exc}") from None
    return out
