#!/usr/bin/env python3
"""The input schemas (`millopt schema scene|study|calibration`) with the jsonschema package, the
validator editors' checks resemble (Debian: python3-jsonschema, installed by scripts/setup).

- Each schema is a valid draft-07 schema (checked against the meta-schema).
- Every shipped scene, study and calibration input under studies/, and every good test input in
  tests/inputs/, validates.
- Every case of the bad-input corpus tests/inputs/bad/ fails the schema (or is not JSON at all),
  except those in BEYOND, which are bad for a reason no schema can state (a file that does not
  exist, a bound that depends on other values); those must pass the schema, so that the list
  stays exact: a case the schema learns to refuse has to leave it.

usage: schema_corpus.py MILLOPT STUDIES_DIR TEST_INPUTS_DIR
"""
import importlib.metadata
import json
import os
import subprocess
import sys

try:
    import jsonschema
except ImportError:
    sys.exit("schema_corpus.py: the jsonschema package is missing: apt install python3-jsonschema (scripts/setup does)")

BEYOND = {
    "calibration-below-limit": "the grinding limit is a ratio of each curve's D_0",
    "calibration-missing-scene-file": "a file that does not exist",
    "calibration-mixed-definitions": "the experiments' scenes must measure E_W with the same settings",
    "calibration-size-above-d0": "sizes at most the curve's first",
    "scene-ball-larger-than-fin-gap": "the gap depends on the pot, the fins and their count",
    "scene-fin-top-wider-than-base": "a trapezoid's top at most its width",
    "scene-ball-larger-than-pot": "the ball against the pot's diameter and length",
    "scene-infinite-mass": "1e999 is JSON syntax; Python reads it as infinity, the loader refuses the overflow",
    "scene-pot-volume": "the volume is the product of diameter and length",
    "scene-missing-convergence": "a file that does not exist",
    "scene-slice-too-long": "at most the pot length",
    "scene-slice-too-short": "at least 7 ball diameters",
    "scene-time-step-unstable": "the stability limit of the scene",
    "scene-too-many-balls": "the charge against the pot",
    "study-budget-below-initial": "the initial design is 2 (d + 1) for d free variables",
    "study-calibration-relative-to-cwd": "a file that does not exist",
    "study-is-a-sweep": "a good sweep study, given to `millopt optimize`",
    "study-min-above-max": "min below max",
    "study-missing-calibration": "a file that does not exist",
    "study-nothing-free": "at least one variable free",
    "study-unreachable-target": "the target between the grinding limit and D_0",
    "sweep-also-fixed": "a swept variable left out of variables",
    "sweep-decreasing": "values increasing",
    "sweep-missing-fixed": "each variable not swept is fixed",
    "sweep-not-a-sweep": "a good optimisation study, given to `millopt sweep`",
    "sweep-rocking-without-rocking": "motion \"rocking\" only with a rocking section",
}


def kind_of(doc):
    """scene, study, calibration, or None for what no user writes (a fitted calibration.json)."""
    if not isinstance(doc, dict) or "relation" in doc or "rungs" in doc:
        return None
    if "experiments" in doc:
        return "calibration"
    if "variables" in doc:
        return "study"
    if "mill" in doc and "balls" in doc and "powder" in doc:
        return "scene"
    return None


def read(path):
    """The parsed document, or None when the file is not JSON (not UTF-8, empty, a syntax error)."""
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (UnicodeDecodeError, json.JSONDecodeError):
        return None


def main():
    millopt, studies, inputs = sys.argv[1:4]
    failures, checked = [], 0
    validators = {}
    for kind in ("scene", "study", "calibration"):
        schema = json.loads(subprocess.run([millopt, "schema", kind], check=True, capture_output=True, text=True).stdout)
        jsonschema.Draft7Validator.check_schema(schema)
        validators[kind] = jsonschema.Draft7Validator(schema)

    good = []
    for folder, _, names in os.walk(studies):
        good += [os.path.join(folder, n) for n in names if n.endswith(".json")]
    good += [os.path.join(inputs, n) for n in os.listdir(inputs) if n.endswith(".json")]
    for path in sorted(good):
        doc = read(path)
        kind = kind_of(doc)
        if kind is None:
            continue
        errors = sorted(validators[kind].iter_errors(doc), key=lambda e: list(e.absolute_path))
        checked += 1
        if errors:
            e = errors[0]
            failures.append("%s (%s): refused: /%s: %s" % (path, kind, "/".join(map(str, e.absolute_path)), e.message))

    bad = os.path.join(inputs, "bad")
    names = sorted(n[:-5] for n in os.listdir(bad) if n.endswith(".json"))
    for name in sorted(set(BEYOND) - set(names)):
        print("note: BEYOND names %s, which tests/inputs/bad/ does not hold" % name)
    for name in names:
        kind = {"scene": "scene", "calibration": "calibration", "study": "study", "sweep": "study"}[name.split("-")[0]]
        doc = read(os.path.join(bad, name + ".json"))
        refused = doc is None or not validators[kind].is_valid(doc)
        checked += 1
        if name in BEYOND and refused:
            failures.append("%s: the schema refuses it now; take it out of BEYOND (%s)" % (name, BEYOND[name]))
        elif name not in BEYOND and not refused:
            failures.append("%s: bad input that the %s schema accepts" % (name, kind))

    for f in failures:
        print("FAIL " + f)
    print("%d files checked (jsonschema %s), %d failures" % (checked, importlib.metadata.version("jsonschema"), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
