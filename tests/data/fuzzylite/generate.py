#!/usr/bin/env python3
"""Regenerates the reference datasets beside every .fll of this folder: `X.fuzzylite8.fld`
with pyfuzzylite 8, and `X.fld` with fuzzylite 6.0 (the Debian package `fuzzylite`, whose
command line writes fuzzylite's own .fld), the reading fcl follows by default.

The models here are our own (written for fcl's tests), in the style of fuzzylite's MATLAB
exports. Each .fld has fuzzylite's layout: a header of input then output names, then rows
of the inputs and outputs with 9 decimals, over a grid of k = floor(1024^(1/n)) points per
input (ends included, the last input changing fastest), rows evaluated in order on one
engine. A rule block without an activation method gets General, as fuzzylite 6 assumes.

Run: pip install pyfuzzylite==8.0.6 && apt-get install -y fuzzylite &&
     python3 tests/data/fuzzylite/generate.py
CI does not run this; it reads the committed .fld files.
"""

import itertools
import math
import pathlib
import subprocess

import fuzzylite as fl


def grid(engine):
    n = len(engine.input_variables)
    k = int(math.floor(1024 ** (1.0 / n) + 1e-9))
    axes = []
    for v in engine.input_variables:
        axes.append([v.minimum + (v.maximum - v.minimum) * i / (k - 1) for i in range(k)])
    return itertools.product(*axes)


def number(x):
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:.9f}"


def generate(path):
    engine = fl.FllImporter().from_string(path.read_text())
    for block in engine.rule_blocks:
        if block.activation is None:
            block.activation = fl.General()
    names = [v.name for v in engine.input_variables + engine.output_variables]
    lines = [" ".join(names)]
    for row in grid(engine):
        for v, x in zip(engine.input_variables, row):
            v.value = x
        engine.process()
        values = list(row) + [float(v.value) for v in engine.output_variables]
        lines.append(" ".join(number(x) for x in values))
    path.with_suffix(".fuzzylite8.fld").write_text("\n".join(lines) + "\n")
    fuzzylite6 = ["fuzzylite", "-i", str(path), "-of", "fld", "-values", "1024"]
    fuzzylite6 += ["-scope", "AllVariables", "-decimals", "9", "-o", str(path.with_suffix(".fld"))]
    subprocess.run(fuzzylite6, check=True)


if __name__ == "__main__":
    here = pathlib.Path(__file__).resolve().parent
    for fll in sorted(here.glob("*.fll")):
        generate(fll)
        print(f"wrote {fll.stem}.fld (fuzzylite 6) and {fll.stem}.fuzzylite8.fld (pyfuzzylite {fl.__version__})")
