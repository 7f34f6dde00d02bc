#!/usr/bin/env python3
"""Reference writer for the vdt-aerodb format (docs/AERODB.md), standard library only.

Use it to produce AeroDB files from Python (CFD post-processing, fusion models, ...):

    from aerodb_writer import write_aerodb
    write_aerodb(path, info={"id": ..., "version": ..., "provenance": ...},
                 reference={"area_m2": ..., "span_m": ..., "chord_m": ..., "moment_reference_point_m": [x, y, z]},
                 tables=[{"name": "CL_0", "interpolation": "linear",
                          "axes": [{"name": "alpha", "breakpoints": [...]}, ...],
                          "data": [...]}, ...])   # data flattened row-major, last axis fastest

The C++ reader checks the checksum written here; the unit test test_aero_io runs `--example` to prove it.
"""
import argparse
import hashlib
import json
import math
import struct

FORMAT_NAME = "vdt-aerodb"
FORMAT_VERSION = 1
COEFFICIENTS = ["CL", "CD", "Cm", "CY", "Cl", "Cn"]
TERMS = ["0", "q", "p", "r", "de", "da", "dr"]
UNITS = {"alpha": "rad", "beta": "rad", "mach": "1", "delta": "rad"}


def _order(table):
    coefficient, term = table["name"].split("_", 1)
    return COEFFICIENTS.index(coefficient) * len(TERMS) + TERMS.index(term)


def canonical_bytes(info, reference, tables):
    """The bytes the SHA-256 checksum covers (docs/AERODB.md, "Checksum")."""
    out = bytearray()

    def u64(v):
        out.extend(struct.pack("<Q", v))

    def f64(v):
        out.extend(struct.pack("<d", float(v)))

    def string(s):
        b = s.encode("utf-8")
        u64(len(b))
        out.extend(b)

    string(FORMAT_NAME)
    u64(FORMAT_VERSION)
    string(info["id"])
    string(info["version"])
    string(info["provenance"])
    for key in ("area_m2", "span_m", "chord_m"):
        f64(reference[key])
    for v in reference["moment_reference_point_m"]:
        f64(v)
    u64(len(tables))
    for t in sorted(tables, key=_order):
        string(t["name"])
        string(t.get("interpolation", "linear"))
        u64(len(t["axes"]))
        for axis in t["axes"]:
            string(axis["name"])
            u64(len(axis["breakpoints"]))
            for v in axis["breakpoints"]:
                f64(v)
        u64(len(t["data"]))
        for v in t["data"]:
            f64(v)
    return bytes(out)


def write_aerodb(path, info, reference, tables):
    for t in tables:
        for v in t["data"]:
            if not math.isfinite(v):
                raise ValueError(f"table {t['name']}: non-finite value {v}")
    document = {
        "format": FORMAT_NAME,
        "format_version": FORMAT_VERSION,
        "database": info,
        "reference": reference,
        "tables": [
            {
                "name": t["name"],
                "interpolation": t.get("interpolation", "linear"),
                "axes": [{"name": a["name"], "unit": UNITS[a["name"]], "breakpoints": [float(v) for v in a["breakpoints"]]}
                         for a in t["axes"]],
                "data": [float(v) for v in t["data"]],
            }
            for t in sorted(tables, key=_order)
        ],
        "checksum": {"algorithm": "sha256",
                     "value": hashlib.sha256(canonical_bytes(info, reference, tables)).hexdigest()},
    }
    with open(path, "w", encoding="utf-8") as f:
        # allow_nan=False: NaN/Infinity are not JSON; repr-based floats read back bit for bit.
        json.dump(document, f, indent=1, allow_nan=False, sort_keys=True)
        f.write("\n")


def _example(path):
    """A minimal complete database: CL_0 = 0.2 + 4 alpha, CL_q = 5, every other required table zero."""
    alpha = [-math.pi, 0.0, math.pi]
    delta = [-0.5, 0.5]
    required = ([(c, "0") for c in COEFFICIENTS] + [(c, "q") for c in ("CL", "CD", "Cm")] +
                [(c, t) for c in ("CY", "Cl", "Cn") for t in ("p", "r", "da", "dr")] +
                [(c, "de") for c in ("CL", "CD", "Cm")])
    tables = []
    for coefficient, term in required:
        name = f"{coefficient}_{term}"
        if term in ("de", "da", "dr"):
            axes, data = [{"name": "delta", "breakpoints": delta}], [0.0, 0.0]
        else:
            axes = [{"name": "alpha", "breakpoints": alpha}]
            data = [0.2 + 4.0 * a for a in alpha] if name == "CL_0" else ([5.0] * 3 if name == "CL_q" else [0.0] * 3)
        tables.append({"name": name, "interpolation": "linear", "axes": axes, "data": data})
    info = {"id": "python-example", "version": "1", "provenance": "aerodb_writer.py --example (\u00b0 UTF-8)"}
    reference = {"area_m2": 0.8544, "span_m": 2.0, "chord_m": 0.2995, "moment_reference_point_m": [0.05, 0.0, -0.1]}
    write_aerodb(path, info, reference, tables)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--example", metavar="PATH", required=True, help="write the example database to PATH")
    _example(parser.parse_args().example)
