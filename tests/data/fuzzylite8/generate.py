#!/usr/bin/env python3
"""Writes pyfuzzylite 8's outputs for fcl's fuzzylite 8 mode (`--compat fuzzylite8`).

For every FLL model, both the conformance corpus's (`../shared/conformance/fuzzylite/**.fll`,
read where it is, never copied) and our own (`models/*.fll`), this evaluates pyfuzzylite 8
on seeded random points and writes the inputs and outputs as an `.fld`:

    corpus/<path relative to the corpus' fuzzylite/ folder, .fll -> .fld>
    models/<name>.fld

Each `.fld` has fuzzylite's layout (a header of input then output names, one row per
point) with every value at full double precision (Python's repr), so that the test's 1e-6
bound measures the engines, not the rounding. The points: the inputs' range minima, then
their maxima, then POINTS uniform draws in each input's range from numpy's PCG64 seeded
with SEED (printed), rows evaluated in order on one engine (lock-previous carries over).

A model pyfuzzylite 8 refuses (to read or to evaluate) gets `<name>.refused` instead,
holding pyfuzzylite's message: fcl must refuse it too in fuzzylite 8 mode.

Run from the workspace root: pip install pyfuzzylite==8.0.6 && python3 tests/data/fuzzylite8/generate.py
CI does not run this; the test (tests/src/fuzzylite8.rs) reads the committed files.
"""

import pathlib
import sys

import fuzzylite as fl
import numpy as np

SEED = 8
POINTS = 200


def number(x):
    return repr(float(x))


def points(engine, rng):
    lows = [v.minimum for v in engine.input_variables]
    highs = [v.maximum for v in engine.input_variables]
    yield lows
    yield highs
    for _ in range(POINTS):
        yield [rng.uniform(lo, hi) for lo, hi in zip(lows, highs)]


def evaluate(text, rng):
    engine = fl.FllImporter().from_string(text)
    names = [v.name for v in engine.input_variables + engine.output_variables]
    lines = [" ".join(names)]
    for row in points(engine, rng):
        for v, x in zip(engine.input_variables, row):
            v.value = x
        engine.process()
        values = list(row) + [np.asarray(v.value).item() for v in engine.output_variables]
        lines.append(" ".join(number(x) for x in values))
    return "\n".join(lines) + "\n"


def generate(model, out):
    # One generator per model, so that adding a model does not move another's points.
    rng = np.random.Generator(np.random.PCG64(SEED))
    out.parent.mkdir(parents=True, exist_ok=True)
    refused = out.with_suffix(".refused")
    try:
        text = evaluate(model.read_text(), rng)
    except Exception as error:  # pyfuzzylite raises ValueError, KeyError, ...
        message = " ".join(str(error).split())
        refused.write_text(f"{type(error).__name__}: {message}\n")
        out.unlink(missing_ok=True)
        return "refused"
    out.write_text(text)
    refused.unlink(missing_ok=True)
    return "written"


def main():
    here = pathlib.Path(__file__).resolve().parent
    root = here.parent.parent.parent
    corpus = root.parent / "shared" / "conformance" / "fuzzylite"
    if not corpus.is_dir():
        sys.exit(f"no corpus at {corpus}")
    print(f"pyfuzzylite {fl.__version__}, seed {SEED}, {POINTS} random points per model")
    jobs = [(m, here / "corpus" / m.relative_to(corpus).with_suffix(".fld"))
            for m in sorted(corpus.rglob("*.fll"))]
    jobs += [(m, m.with_suffix(".fld")) for m in sorted((here / "models").glob("*.fll"))]
    for model, out in jobs:
        print(f"{generate(model, out)}: {out.relative_to(root)}")


if __name__ == "__main__":
    main()
