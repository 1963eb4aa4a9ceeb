#!/usr/bin/env python3
"""The user's guide against the tool and the tree: in README.md and docs/**/*.md,

- every `millopt SUBCOMMAND ...` shown (code blocks and inline code) names a subcommand the
  binary has, and every `--option` in it is one that subcommand's --help lists; every
  subcommand has a row in the README's table of commands;
- every repository path shown in inline code (studies/..., results/..., tests/..., ...) exists,
  unless it holds a placeholder (DIR, <...>, {a,b}, *) or is a run's output (results/runs/);
- every relative Markdown link points at a file or folder that exists, and its #anchor at a
  heading of the target page.

usage: commands_and_links.py REPO_ROOT MILLOPT_BINARY
"""
import glob
import os
import re
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from check import fail, fences, finish, millopt, root  # noqa: E402


def run_help(args):
    r = subprocess.run([millopt] + args + ["--help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return r.stdout


top = run_help([])
subcommands = set(re.findall(r"^  ([\w-]+)\s{2,}", top.split("Subcommands:")[-1], re.M))
if not subcommands:
    fail("millopt --help lists no subcommands")
options = {s: set(re.findall(r"(--[a-z0-9-]+)", run_help([s]))) for s in subcommands}

pages = [os.path.join(root, "README.md")] + sorted(glob.glob(os.path.join(root, "docs", "**", "*.md"), recursive=True))


def slug(heading):
    """GitHub's anchor for a heading."""
    s = heading.strip().lower()
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", "-")


def anchors(page):
    return {slug(h) for h in re.findall(r"^#+ (.*)$", "\n".join(fences(page)[1]), re.M)}


commands_seen = 0
for page in pages:
    rel = os.path.relpath(page, root)
    # Commands: code blocks (with their line continuations joined) and inline code.
    blocks, prose_lines = fences(page)
    snippets = [line for _, _, block in blocks for line in block.replace("\\\n", " ").splitlines()]
    prose = "\n".join(prose_lines)
    snippets += re.findall(r"`([^`\n]+)`", prose)
    for s in snippets:
        for m in re.finditer(r"(?:^|[\s/])millopt\s+([a-z][a-z-]*)((?:\s+[^\s|;&]+)*)", s):
            sub, rest = m.group(1), m.group(2)
            if sub not in subcommands:
                if re.fullmatch(r"[a-z]+", sub) and sub not in ("on", "and", "or", "the", "stands", "from", "command"):
                    fail("%s: `millopt %s`: no such subcommand (has %s)" % (rel, sub, ", ".join(sorted(subcommands))))
                continue
            commands_seen += 1
            for opt in re.findall(r"(?<![\w-])(--[a-z0-9-]+)", rest):
                if opt not in options[sub]:
                    fail("%s: `millopt %s ... %s`: %s --help has no %s" % (rel, sub, opt, sub, opt))

    # Repository paths in inline code.
    for code in re.findall(r"`([^`\n]+)`", prose):
        for p in code.split():
            p = p.rstrip(",.;:)")
            if not re.match(r"(studies|results|scripts|docs|tests|bench|src|optimizer|runner|\.ci)/", p):
                continue
            if re.search(r"[A-Z]{3}|[<>{}*]|results/runs/|NNN", p):
                continue
            # a benchmark program may be named by its target (bench/NAME for bench/NAME.cpp)
            if not os.path.exists(os.path.join(root, p)) and not os.path.exists(os.path.join(root, p + ".cpp")):
                fail("%s: `%s` does not exist in the repository" % (rel, p))

    # Relative links and their anchors.
    for target in re.findall(r"\]\(([^)\s]+)\)", prose):
        if re.match(r"[a-z]+:", target):
            continue
        path, _, anchor = target.partition("#")
        full = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
        if not os.path.exists(full):
            fail("%s: link %s: %s does not exist" % (rel, target, os.path.relpath(full, root)))
        elif anchor and full.endswith(".md") and anchor not in anchors(full):
            fail("%s: link %s: no heading with that anchor in %s" % (rel, target, os.path.relpath(full, root)))
        elif not os.path.realpath(full).startswith(os.path.realpath(root) + os.sep) and os.path.realpath(full) != os.path.realpath(root):
            fail("%s: link %s points outside the repository" % (rel, target))

# Every subcommand has its row in the README's table of commands.
readme = open(os.path.join(root, "README.md"), encoding="utf-8").read()
table = re.search(r"^## Commands$(.*?)^## ", readme, re.M | re.S)
listed = set(re.findall(r"^\| `([a-z-]+)[ `]", table.group(1), re.M)) if table else set()
if not table:
    fail("README.md: no '## Commands' section")
for sub in sorted(subcommands - listed):
    fail("README.md: the table of commands has no row for `%s` (millopt --help lists it)" % sub)
for sub in sorted(listed - subcommands):
    fail("README.md: the table of commands lists `%s`, which millopt --help does not" % sub)

if commands_seen < 10:
    fail("only %d millopt commands found in the pages (has the extraction broken?)" % commands_seen)
finish("%d commands checked in %d pages" % (commands_seen, len(pages)))
