"""Shared by the docs checks: their two arguments (the repository root and the millopt binary),
`fail`, which counts and reports, then `finish`, which prints the closing line and exits, and
`fences`, which splits a page at its ``` fences."""
import sys

root, millopt = sys.argv[1], sys.argv[2]
failures = []


def fail(message):
    failures.append(message)
    print("FAIL: " + message)


def finish(summary):
    print("%s; %d failed" % (summary, len(failures)))
    sys.exit(1 if failures else 0)


def fences(path):
    """A Markdown page split at its ``` fences: its code blocks in order, as (language, the last
    non-blank prose line before the block, the block's text), and its prose lines. A block left
    open at the end of the page is neither."""
    blocks, prose, block, lang, intro, last = [], [], None, "", "", ""
    for line in open(path, encoding="utf-8").read().splitlines():
        if line.startswith("```"):
            if block is None:
                block, lang, intro = [], line[3:].strip(), last
            else:
                blocks.append((lang, intro, "\n".join(block)))
                block = None
        elif block is not None:
            block.append(line)
        else:
            prose.append(line)
            if line.strip():
                last = line
    return blocks, prose
