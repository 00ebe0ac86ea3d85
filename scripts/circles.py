#!/usr/bin/env python3
"""Fails if the Rust sources import each other in a circle, between files or between folders.

A circle (error.rs -> task.rs -> ... -> error.rs, as there was) means files that cannot be read,
tested or moved apart. For each crate (src/, trainer/src/, measure/src/) this builds the graph
"file A names an item defined in file B" from `use` trees and `crate::`/`super::`/`self::` paths
(comments and string literals removed), where a name re-exported by a folder's mod.rs resolves
to the file that defines it. `mod x;` declarations and the re-exports themselves are not edges:
a folder's mod.rs is its table of contents. Prints every strongly connected component of more
than one file, and of more than one top-level folder of a crate (`src/geometry/` ... `src/web/`
must layer), and exits 1 if there is any.

`--self-test` runs the checker on a small crate with a circle and one without (a negative
control: the check can fail).
"""
import os
import re
import sys
import tempfile

ITEM = re.compile(
    r"\b(?:fn|struct|enum|trait|type|const|static|union|macro_rules!)\s+([A-Za-z_]\w*)"
)
MOD_DECL = re.compile(r"^\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+(\w+)\s*;", re.M)
INLINE_MOD = re.compile(r"\bmod\s+(\w+)\s*\{")
USE = re.compile(r"\b((?:pub(?:\([^)]*\))?\s+)?)use\s+([^;]+);")
PATH = re.compile(r"\b(crate|super|self)((?:\s*::\s*\w+)+)")


def strip(text):
    """The source without comments, string and char literals (kept as blanks, same length)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "r" and re.match(r'r#*"', text[i:]) and (i == 0 or not text[i - 1].isalnum()):
            hashes = re.match(r"r(#*)\"", text[i:]).group(1)
            end = text.find('"' + hashes, i + 2 + len(hashes))
            j = n if end < 0 else end + 1 + len(hashes)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append(re.sub(r"[^\n]", " ", text[i : j + 1]))
            i = j + 1
        elif c == "'" and re.match(r"'(\\.|[^\\'])'", text[i:]):
            m = re.match(r"'(\\.|[^\\'])'", text[i:])
            out.append(" " * len(m.group(0)))
            i += len(m.group(0))
        else:
            out.append(c)
            i += 1
    return "".join(out)


def expand(tree):
    """`a::{b, c::{d, e as f}}` -> [['a','b'], ['a','c','d'], ['a','c','e']]; a glob stays `*`."""
    tree = re.sub(r"\s+", "", re.sub(r"\s+as\s+\w+", "", tree))

    def split_top(s):
        parts, depth, cur = [], 0, ""
        for ch in s:
            if ch == "," and depth == 0:
                parts.append(cur)
                cur = ""
                continue
            depth += ch == "{"
            depth -= ch == "}"
            cur += ch
        return parts + [cur] if cur else parts

    def go(s):
        if "{" not in s:
            return [[p for p in s.split("::") if p]]
        head, rest = s.split("{", 1)
        prefix = [p for p in head.split("::") if p]
        return [prefix + tail for part in split_top(rest[: rest.rfind("}")]) for tail in go(part)]

    return [seg for seg in go(tree) if seg]


class Crate:
    def __init__(self, root_file):
        self.files = {}  # module path tuple -> file
        self.text = {}  # file -> stripped text
        self.items = {}  # module path -> set of names defined there
        self.reexports = {}  # module path -> {name: absolute path list}
        self.span_mods = {}  # file -> [(start, end, module path)] for inline `mod x { }`
        self._load(root_file, ())

    def _load(self, path, module):
        self.files[module] = path
        text = strip(open(path, encoding="utf-8").read())
        self.text[path] = text
        self.items.setdefault(module, set()).update(ITEM.findall(text))
        spans = []
        for m in INLINE_MOD.finditer(text):
            depth, j = 1, m.end()
            while j < len(text) and depth:
                depth += text[j] == "{"
                depth -= text[j] == "}"
                j += 1
            inner = module + (m.group(1),)
            spans.append((m.start(), j, inner))
            self.items.setdefault(inner, set()).update(ITEM.findall(text[m.end() : j]))
        self.span_mods[path] = spans
        here = os.path.dirname(path)
        base = os.path.basename(path)
        own = here if base in ("mod.rs", "lib.rs", "main.rs") else os.path.join(here, base[:-3])
        for name in MOD_DECL.findall(text):
            for cand in (os.path.join(own, name + ".rs"), os.path.join(own, name, "mod.rs")):
                if os.path.exists(cand):
                    self._load(cand, module + (name,))
                    break
        for m in USE.finditer(text):
            if not m.group(1).strip():
                continue
            mod_here = self.module_at(path, m.start(), module)
            for seg in expand(m.group(2)):
                full = self.absolute(seg, mod_here)
                if full and seg[-1] != "*":
                    self.reexports.setdefault(mod_here, {})[seg[-1]] = full

    def module_at(self, path, pos, module):
        best = module
        for start, end, inner in self.span_mods.get(path, []):
            if start <= pos < end and len(inner) > len(best):
                best = inner
        return best

    def absolute(self, seg, here):
        """An absolute module path (a list) for a path as written in module `here`, or None (external)."""
        if not seg:
            return None
        out = list(here)
        if seg[0] == "crate":
            out, seg = [], seg[1:]
        elif seg[0] in ("super", "self"):
            while seg and seg[0] in ("super", "self"):
                if seg[0] == "super" and out:
                    out.pop()
                seg = seg[1:]
        elif tuple(here + (seg[0],)) in self.files or seg[0] in self.items.get(here, ()):
            pass
        else:
            return None  # an external crate, std, or a name resolved by another import
        return out + list(seg)

    def origin(self, full, seen=None):
        """The file that defines the item at absolute path `full` (None if unresolved)."""
        seen = seen or set()
        key = tuple(full)
        if key in seen:
            return None
        seen.add(key)
        # Walk down the module tree as far as the path names modules.
        mod, i = (), 0
        while i < len(full) and mod + (full[i],) in self.files:
            mod, i = mod + (full[i],), i + 1
        # Inline modules: attribute them to their file.
        while i < len(full) and mod + (full[i],) in self.items:
            mod, i = mod + (full[i],), i + 1
        if i == len(full):
            return self.file_of(mod)
        name = full[i]
        if name in self.reexports.get(mod, {}):
            return self.origin(self.reexports[mod][name] + full[i + 1 :], seen)
        return self.file_of(mod)

    def file_of(self, mod):
        while mod not in self.files:
            mod = mod[:-1]
        return self.files[mod]

    def edges(self):
        g = {f: set() for f in self.text}
        for mod, path in self.files.items():
            text = self.text[path]
            skip = [(m.start(), m.end()) for m in USE.finditer(text) if m.group(1).strip()]
            skip += [(m.start(), m.end()) for m in MOD_DECL.finditer(text)]
            refs = []
            for m in USE.finditer(text):
                if not m.group(1).strip():
                    here = self.module_at(path, m.start(), mod)
                    refs += [(seg, here) for seg in expand(m.group(2))]
            for m in PATH.finditer(text):
                if any(a <= m.start() < b for a, b in skip) or in_use(text, m.start()):
                    continue
                seg = [m.group(1)] + [s for s in re.split(r"\s*::\s*", m.group(2)) if s]
                refs.append((seg, self.module_at(path, m.start(), mod)))
            for seg, here in refs:
                if seg[-1] == "*":
                    seg = seg[:-1]
                full = self.absolute(seg, here)
                if full is None:
                    continue
                target = self.origin(full)
                if target and target != path:
                    g[path].add(target)
        return g


def in_use(text, pos):
    start = text.rfind(";", 0, pos)
    return re.search(r"\buse\s", text[start + 1 : pos]) is not None


def components(g):
    """Tarjan's strongly connected components of more than one node."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in g.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(g):
        if v not in index:
            visit(v)
    return out


def folders(g, src):
    """The graph between a crate's top-level modules: a folder (or a file) of `src` per node."""
    top = lambda f: re.sub(r"\.rs$", "", os.path.relpath(f, src).split(os.sep)[0])
    out = {}
    for a, bs in g.items():
        out.setdefault(top(a), set()).update(top(b) for b in bs if top(b) != top(a))
    return out


def check(roots):
    """Circles between files, then between a crate's top-level folders (so the folders layer)."""
    bad = []
    for root in roots:
        if os.path.exists(root):
            g = Crate(root).edges()
            src = os.path.dirname(root)
            bad += components(g)
            bad += [[os.path.join(src, m) + " (folder)" for m in c] for c in components(folders(g, src))]
    return bad


def self_test():
    base = {
        "src/lib.rs": "mod error;\npub mod geo;\npub use error::Error;\n",
        "src/error.rs": "// crate::geo::Arm in a comment is no edge\npub enum Error { A }\n",
        "src/geo/mod.rs": "mod arm;\nmod link;\npub use arm::Arm;\npub(crate) use link::{link, Link};\n",
        "src/geo/arm.rs": 'use super::link;\npub struct Arm;\nfn f() -> &str { "crate::geo::x" }\n',
        "src/geo/link.rs": "pub struct Link;\npub fn link() {}\n#[cfg(test)]\nmod tests { use super::*; }\n",
    }

    def run(extra):
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "src", "geo"))
            for name, text in base.items():
                with open(os.path.join(d, name), "w") as f:
                    f.write(text + extra.get(name, ""))
            return [sorted(os.path.basename(f) for f in c) for c in check([os.path.join(d, "src", "lib.rs")])]

    assert run({}) == [], f"a tree was reported as a circle: {run({})}"
    two = run({"src/geo/link.rs": "use crate::geo::Arm as A;\n"})
    assert two == [["arm.rs", "link.rs"]], f"arm <-> link (through a re-export) not found: {two}"
    three = {
        "src/error.rs": "fn g() { let _ = crate::geo::Arm; }\n",
        "src/geo/link.rs": "fn h() -> crate::Error { crate::Error::A }\n",
    }
    found = run(three)
    assert found[:1] == [["arm.rs", "error.rs", "link.rs"]], f"error -> arm -> link -> error not found: {found}"
    layered = {
        "src/error.rs": "fn g() { crate::geo::link(); }\n",
        "src/geo/arm.rs": "use crate::Error;\n",
    }
    found = run(layered)
    assert found == [["error (folder)", "geo (folder)"]], f"error <-> geo/ (folders) not found: {found}"
    print("circles: self-test passed (circles of two and three files, and of folders, are found; a tree is not)")


def main():
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    if "--self-test" in sys.argv:
        self_test()
        return 0
    roots = [os.path.join(here, p) for p in ("src/lib.rs", "trainer/src/main.rs", "measure/src/main.rs", "measure/src/lib.rs")]
    bad = check(roots)
    for comp in bad:
        print("circles: FAIL these files import each other in a circle:", file=sys.stderr)
        for f in comp:
            print("  " + os.path.relpath(f, here), file=sys.stderr)
    if bad:
        return 1
    n = sum(len(Crate(r).files) for r in roots if os.path.exists(r))
    print(f"circles: none among {n} Rust modules")
    return 0


if __name__ == "__main__":
    sys.exit(main())
