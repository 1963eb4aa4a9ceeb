#!/usr/bin/env python3
"""Checks a report page: `html_check.py page PAGE.html` parses it with html.parser and fails on
unbalanced or misnested tags, unknown entities, images that are not embedded PNGs, and a page
without its title and headings; `html_check.py screenshot SHOT.png` fails on a blank (one-colour
or near-uniform) PNG, decoded with zlib alone."""
import html.parser
import struct
import sys
import zlib

VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source", "track", "wbr"}
ENTITIES = {"amp", "lt", "gt", "quot", "apos", "nbsp"}


class Strict(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=False)
        self.stack, self.errors, self.count = [], [], {}

    def where(self):
        line, col = self.getpos()
        return f"line {line}, column {col}"

    def handle_starttag(self, tag, attrs):
        self.count[tag] = self.count.get(tag, 0) + 1
        a = dict(attrs)
        if tag == "img":
            if not a.get("alt"):
                self.errors.append(f"{self.where()}: <img> without alt text")
            if not (a.get("src") or "").startswith("data:image/png;base64,"):
                self.errors.append(f"{self.where()}: <img> not an embedded PNG")
        if tag not in VOID:
            self.stack.append((tag, self.where()))

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in VOID:
            self.stack.pop()

    def handle_endtag(self, tag):
        if tag in VOID:
            self.errors.append(f"{self.where()}: end tag of the void element <{tag}>")
        elif not self.stack:
            self.errors.append(f"{self.where()}: </{tag}> with nothing open")
        elif self.stack[-1][0] != tag:
            self.errors.append(f"{self.where()}: </{tag}> closes <{self.stack[-1][0]}> opened at {self.stack[-1][1]}")
        else:
            self.stack.pop()

    def handle_entityref(self, name):
        if name not in ENTITIES:
            self.errors.append(f"{self.where()}: unknown entity &{name};")


def page(path):
    p = Strict()
    p.feed(open(path, encoding="utf-8").read())
    p.close()
    errors = p.errors + [f"<{t}> opened at {w} is never closed" for t, w in p.stack]
    for tag in ("html", "head", "body", "title", "h1"):
        if p.count.get(tag, 0) != 1:
            errors.append(f"{p.count.get(tag, 0)} <{tag}> elements, expected 1")
    if p.count.get("h2", 0) < 2:
        errors.append("fewer than two sections (<h2>)")
    return errors


def screenshot(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return [f"{path} is not a PNG"]
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height = struct.unpack(">II", body[:8])
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    # A blank page is one colour: after PNG's row filters nearly every byte is 0 (or the colour's).
    distinct = len(set(raw))
    busy = sum(1 for b in raw if b not in (0, 255)) / max(1, len(raw))
    if width < 100 or height < 100:
        return [f"{width} x {height}: too small for a page"]
    if distinct < 16 or busy < 0.001:
        return [f"the screenshot looks blank: {distinct} distinct byte values, {100 * busy:.3f} % of bytes neither 0 nor 255"]
    return []


if __name__ == "__main__":
    kind, path = sys.argv[1], sys.argv[2]
    problems = page(path) if kind == "page" else screenshot(path)
    for e in problems:
        print(f"{path}: {e}")
    sys.exit(1 if problems else 0)
