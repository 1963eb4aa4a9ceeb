#!/usr/bin/env python3
"""Every command shown in README.md and docs/tutorial.md runs, at a toy fidelity.

The shell commands of each page's ```sh blocks (backslash continuations joined, comments
dropped) run in document order in a fresh sandbox that looks like the repository root: a copy of
studies/ and scripts/, build/src/millopt linked to the binary under test and a `millopt` on PATH.
A ```json block introduced by a line naming a file (`mymill/study.json`:) is written there, in
its place in the page, unless it is a shipped file (studies/...) shown as an example. Before anything runs, every input
in the sandbox (the copied studies, the pages' files) is rewritten to a toy version (toy(), over
the keys, whatever the file), and the shipped calibrations are remade from their inputs at that
fidelity, so that the studies match them. Each command must exit 0 and write the files its
subcommand writes (OUTPUTS); the first failure stops that page. Commands that cannot run here are
in SKIP, with the reason printed.

usage: commands_run.py REPO_ROOT MILLOPT_BINARY
"""
import json
import math
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from check import fail, fences, finish, millopt, root  # noqa: E402

PAGES = ["README.md", "docs/tutorial.md"]
SKIP = {  # a command's first word: why it does not run here
    "scripts/quickstart": "installs packages, builds the project and runs the whole quickstart",
    "scripts/test": "installs packages, builds the project and runs the whole suite: CI runs it itself",
    "srun": "no Slurm here",
    "sbatch": "no Slurm here",
}
# What each subcommand writes in its --out (report: in its DIR), as README.md's table says.
OUTPUTS = {
    "simulate": ["summary.json"],
    "convergence": ["convergence.md", "convergence.csv", "convergence.json"],
    "calibrate": ["calibration.json", "report.md"],
    "plan-calibration": ["plan.md", "plan.json", "calibration-template.json"],
    "optimize": ["journal.jsonl", "best.json", "summary.md", "evaluations.csv"],
    "sweep": ["journal.jsonl", "summary.md", "evaluations.csv", "sweep.json", "points"],
    "report": ["report.md", "report.html"],
}

# --- the toy fidelity ----------------------------------------------------------------------------
TOY_BALLS = 100          # balls in the largest charge a scene or study can hold
TOY_MODULUS = 5e6        # Pa, balls and wall (as tests/inputs/study-tiny-surrogate.json)
TOY_RUN = {"settle_time": 0.05, "warmup_revolutions": 0.2, "sample_revolutions": 2}
TOY_OPTIMIZER = {"max_evaluations": 6, "initial_designs": 4, "batch_size": 2}


def numbers(spec):
    """A design variable's values: a number, {"values": [...]} or {"min", "max"}."""
    if isinstance(spec, (int, float)):
        return [spec]
    if isinstance(spec, dict):
        return list(spec.get("values", [])) + [spec[k] for k in ("min", "max") if k in spec]
    return []


def scale_variable(spec, factor):
    if isinstance(spec, (int, float)):
        return spec * factor
    if isinstance(spec, dict):
        spec = dict(spec)
        if "values" in spec:
            spec["values"] = [v * factor for v in spec["values"]]
        for k in ("min", "max"):
            if k in spec:
                spec[k] *= factor
    return spec


def toy_run(run):
    run.pop("target_relative_error", None)  # its table names a run made at full fidelity
    run.pop("convergence", None)
    for key, value in TOY_RUN.items():
        run[key] = min(run.get(key, value), value) if key != "sample_revolutions" else value


def toy_charge(node):
    """A scene or a study (any object with a `mill`), in place: a smaller pot (diameter and length
    scaled, fins with the diameter, the powder and a ball count with the volume) holding at most
    about TOY_BALLS balls, soft balls and wall, few revolutions, a small search."""
    mill, variables = node["mill"], node.get("variables", {})
    sweep = node.get("sweep", [])
    for axis in sweep if isinstance(sweep, list) else []:
        if isinstance(axis, dict) and len(axis.get("values", [])) > 2:
            axis["values"] = [axis["values"][0], axis["values"][-1]]

    def swept(name):
        return [v for a in sweep if isinstance(a, dict) and a.get("variable") == name for v in a.get("values", [])]

    balls = node.setdefault("balls", {})
    sizes = numbers(balls.get("diameter")) + numbers(variables.get("ball_diameter")) + swept("ball_diameter")
    fills = numbers(balls.get("fill")) + numbers(variables.get("fill")) + swept("fill")
    if "volume" in mill:
        ratio = mill.get("length_to_diameter", 2.0)
        diameter = (4 * mill["volume"] / (math.pi * ratio)) ** (1 / 3)
        length = ratio * diameter
    else:
        diameter, length = mill.get("diameter", 0), mill.get("length", 0)
    if sizes and diameter > 0 and length > 0:
        porosity = balls.get("bed_porosity", 0.4)
        count = balls.get("count") or (max(fills, default=0.35) * (1 - porosity) * math.pi * diameter ** 2 * length / 4
                                       / (math.pi * min(sizes) ** 3 / 6))
        if count > TOY_BALLS:
            v = TOY_BALLS / count
            s_d = min(1.0, max(v ** (1 / 3), 5 * max(sizes) / diameter))
            s_l = min(1.0, max(v / s_d ** 2, 2.5 * max(sizes) / length))
            v = s_d ** 2 * s_l
            if "volume" in mill:
                mill["volume"] *= v
                mill["length_to_diameter"] = mill.get("length_to_diameter", 2.0) * s_l / s_d
            else:
                mill["diameter"] *= s_d
                mill["length"] *= s_l
            fins = mill.get("fins", {})
            for k in ("height", "width"):
                if k in fins:
                    fins[k] *= s_d
            if "fin_height" in variables:
                variables["fin_height"] = scale_variable(variables["fin_height"], s_d)
            for axis in sweep:
                if isinstance(axis, dict) and axis.get("variable") == "fin_height":
                    axis["values"] = [h * s_d for h in axis["values"]]
            if "count" in balls:
                balls["count"] = max(1, round(balls["count"] * v))
            if "mass" in node.get("powder", {}):
                node["powder"]["mass"] *= v
            length *= s_l
    balls["youngs_modulus"] = TOY_MODULUS
    if isinstance(node.get("wall"), dict):
        node["wall"]["youngs_modulus"] = TOY_MODULUS
    runs = [node.setdefault("run", {})]
    fidelity = node.get("fidelity", {})
    runs += [fidelity[level]["run"] for level in ("explore", "confirm") if "run" in fidelity.get(level, {})]
    for run in runs:
        toy_run(run)
        if run.get("periodic_slice", 0) > length:
            run.pop("periodic_slice")
            run.pop("end_correction", None)
    if "confirm" in fidelity:
        fidelity["confirm_designs"] = 1
    if isinstance(node.get("output"), dict) and "snapshot_times" in node["output"]:
        node["output"]["snapshot_times"] = [0.0]
    optimizer = node.get("optimizer")
    if isinstance(optimizer, dict):
        if optimizer.get("algorithm", "surrogate") == "surrogate":
            for key, value in TOY_OPTIMIZER.items():
                optimizer[key] = min(optimizer.get(key, value), value) if key != "batch_size" else value
        else:
            optimizer["max_evaluations"] = min(optimizer.get("max_evaluations", 60),
                                               max(TOY_OPTIMIZER["max_evaluations"], len(sizes)))


def toy(node):
    """Every scene and study in a JSON document (a calibration input's inline scenes too)."""
    if isinstance(node, dict):
        if isinstance(node.get("mill"), dict):
            toy_charge(node)
        for value in node.values():
            toy(value)
    elif isinstance(node, list):
        for value in node:
            toy(value)
    return node


def is_calibration_output(doc):
    return isinstance(doc, dict) and "relation" in doc and "ew_definition" in doc


# --- the pages -----------------------------------------------------------------------------------

def steps(page):
    """The page's steps in order: ("run", command) and ("write", path, text)."""
    out = []
    for lang, intro, text in fences(os.path.join(root, page))[0]:
        if lang == "sh":
            for command in re.sub(r"\s*\\\n\s*", " ", text).splitlines():
                command = re.sub(r"(^|\s)#.*$", "", command).strip()
                if command:
                    out.append(("run", command))
        elif lang == "json":
            named = re.findall(r"`([\w./-]+/[\w.-]+\.json)`", intro)
            if named and intro.rstrip().endswith(":"):
                out.append(("write", named[-1], text))
    return out


def tail(path, lines=25):
    with open(path, encoding="utf-8", errors="replace") as f:
        return "".join(f.readlines()[-lines:])


def expected_outputs(command):
    """The files `command` must have written, relative to the sandbox."""
    words = shlex.split(command)
    at = next((i for i, w in enumerate(words) if os.path.basename(w) == "millopt"), None)
    if at is None or at + 1 >= len(words):
        return []
    sub, rest = words[at + 1], words[at + 2:]
    if sub == "report":
        folder = next((w for w in rest if not w.startswith("-")), None)
    else:
        folder = rest[rest.index("--out") + 1] if "--out" in rest[:-1] else None
    if folder is None or sub not in OUTPUTS:
        return []
    names = ["estimate.json"] if sub == "optimize" and "--estimate" in rest else OUTPUTS[sub]
    return [os.path.join(folder, n) for n in names]


def make_template(base, env):
    """The toy tree every page starts from: studies/ and scripts/ copied, the inputs made toys, the
    calibrations remade from their inputs."""
    template = os.path.join(base, "template")
    os.makedirs(os.path.join(template, "build", "src"))
    os.symlink(os.path.abspath(millopt), os.path.join(template, "build", "src", "millopt"))
    shutil.copytree(os.path.join(root, "studies"), os.path.join(template, "studies"))
    shutil.copytree(os.path.join(root, "scripts"), os.path.join(template, "scripts"))
    calibrations = []
    for folder, _, files in sorted(os.walk(os.path.join(template, "studies"))):
        for name in sorted(f for f in files if f.endswith(".json")):
            path = os.path.join(folder, name)
            doc = json.load(open(path, encoding="utf-8"))
            if is_calibration_output(doc):
                calibrations.append((path, doc))
            else:
                with open(path, "w", encoding="utf-8") as f:
                    json.dump(toy(doc), f, indent=1)
    for path, doc in calibrations:
        source = doc.get("provenance", {}).get("input", "")
        rel = os.path.relpath(os.path.dirname(path), template)
        if not source or not os.path.exists(os.path.join(template, source)):
            fail("%s: its input %r is not in the tree, so it cannot be remade at the toy fidelity" % (rel, source))
            continue
        command = "millopt calibrate %s --out %s --workers 2" % (source, rel)
        if not run(command, template, env, base, "setup"):
            return None
    return template


def run(command, cwd, env, base, label):
    log = os.path.join(base, "last.log")
    start = time.monotonic()
    with open(log, "w", encoding="utf-8") as out:
        try:
            rc = subprocess.run(["bash", "-c", command], cwd=cwd, env=env, stdout=out, stderr=subprocess.STDOUT,
                                timeout=300).returncode
        except subprocess.TimeoutExpired:
            rc = "timeout (300 s)"
    print("%7.1f s  %s: %s" % (time.monotonic() - start, label, command), flush=True)
    if rc != 0:
        fail("%s: `%s` exited %s; the end of its output:\n%s" % (label, command, rc, tail(log)))
        return False
    missing = [p for p in expected_outputs(command) if not os.path.exists(os.path.join(cwd, p))]
    if missing:
        fail("%s: `%s` exited 0 but did not write %s; the end of its output:\n%s"
             % (label, command, ", ".join(missing), tail(log)))
        return False
    return True


def main():
    base = tempfile.mkdtemp(prefix="millopt-docs-run-")
    bindir = os.path.join(base, "bin")
    os.makedirs(bindir)
    os.symlink(os.path.abspath(millopt), os.path.join(bindir, "millopt"))
    env = dict(os.environ, PATH=bindir + os.pathsep + os.environ.get("PATH", ""), OMP_WAIT_POLICY="passive",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    if os.geteuid() == 0:
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    has_mpi = shutil.which("mpirun") and shutil.which("ldd") and "libmpi" in subprocess.run(
        ["ldd", millopt], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True).stdout
    ran, pages = 0, {page: steps(page) for page in PAGES}
    shown = sum(1 for page_steps in pages.values() for s in page_steps if s[0] == "run")
    if shown < 20:
        fail("only %d commands found in %s (has the extraction broken?)" % (shown, " and ".join(PAGES)))
    try:
        template = make_template(base, env)
        for page in PAGES if template else []:
            sandbox = os.path.join(base, page.replace("/", "_"))
            shutil.copytree(template, sandbox, symlinks=True)
            for step in pages[page]:
                if step[0] == "write":
                    path = os.path.join(sandbox, step[1])
                    if os.path.exists(os.path.join(template, step[1])):
                        continue  # a shipped file (studies/...) shown as an example
                    os.makedirs(os.path.dirname(path), exist_ok=True)
                    with open(path, "w", encoding="utf-8") as f:
                        json.dump(toy(json.loads(step[2])), f, indent=1)
                    print("           %s: wrote %s" % (page, step[1]))
                    continue
                command = step[1]
                first = command.split()[0]
                if first in SKIP or (first == "mpirun" and not has_mpi):
                    why = SKIP.get(first, "no mpirun here, or millopt built without MPI")
                    print("  skipped  %s: %s (%s)" % (page, command, why))
                    continue
                ran += 1
                if not run(command, sandbox, env, base, page):
                    print("the rest of %s is not run" % page)
                    break
    finally:
        shutil.rmtree(base, ignore_errors=True)
    finish("%d of the %d commands of %s ran" % (ran, shown, " and ".join(PAGES)))


main()
