#!/usr/bin/env python3
"""Checks the scene-file keys of every plugin three ways: the key table in its
source, the keys its code reads, and the tables of docs/scene-format.md.

Every plugin that reads keys from a scene file (a material, a shape, a light, a
medium, a phase function, the camera, the film, the render settings) has a
table of its keys in a C++ line comment directly above the function that reads
them (its create()):

    // Keys of the `dielectric` material:
    // | key     | default | range         | meaning                              |
    // |---------|---------|---------------|--------------------------------------|
    // | ior     | 1.5046  | [0.001, 1000] | index of refraction on the back side |

The first line, `// Keys of the `NAME` KIND:`, names the plugin; a parenthesis
may follow KIND (`// Keys of the `shape` block (common to every shape type):`),
and a plugin that takes no keys says so on that line alone
(`// Keys of the `null` material: none.`). The columns are exactly key,
default, range and meaning; a key of a nested mapping is written with a dot
(`look_at.origin`). Consecutive tables cover the one function below them
together (`isotropic` and `hg` above PhaseFunction::create). A table in a header
file covers the functions named `read` of the .cpp beside it, and tables with
the same NAME and KIND are one plugin (the `render` block: trace_settings.h,
render_settings.h and spbpm_settings.h).

The checks:

1. Source against code. In the function a table covers, the keys read are the
   string literals passed to SceneNode's getters: get*("key"), has("key"),
   child("key"), optionalChild("key"), failAt("key", ...), on the function's
   SceneNode parameter (a key) or on a node taken from it by child() or
   optionalChild() (a dotted key). Helper functions that are passed the node are
   followed, unless they have a key table of their own. The script fails if the
   code reads a key that the tables lack, or a table lists a key the code never
   reads. `type`, which chooses the plugin, need not be listed. A key given to a
   getter as a variable is not seen. A few keys are read outside the plugin's
   own function (EXTRA_READERS below names where). A `// | key |` table
   without its `// Keys of the` line is an error too. `--verbose` prints the
   keys found for each plugin.

2. Docs against source. docs/scene-format.md holds each plugin's keys between
   markers, generated from the source tables:

       <!-- keys: dielectric material -->
       | key | default | range | meaning |
       ...
       <!-- end keys -->

   A marker may name several plugins, separated by commas
   (`<!-- keys: diffuse material, null material -->`); their table then has a
   first column, `type`. Every source table must appear in exactly one marker,
   and each marked table must give the source's keys, defaults, ranges and
   meanings (compared with whitespace, backticks and `*` ignored), in the
   source's order. A meaning's word "extension" is written **extension** there.
   On a mismatch the script prints what differs; `--write` regenerates every
   marked table from the source tables.

Usage:
    python3 scripts/check_scene_keys.py          check; exit status 1 on any mismatch
    python3 scripts/check_scene_keys.py --write  rewrite the doc's marked tables from the source

Python 3 standard library only.
"""
import argparse
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SOURCE_DIRS = ["renderer", "media", "jobs"]
DOC = "docs/scene-format.md"
COLUMNS = ["key", "default", "range", "meaning"]

# Keys a plugin's table lists that are read elsewhere: (name, kind) -> (file,
# function, the path of the plugin's node there).
EXTRA_READERS = {
    ("perspective", "camera"): [("renderer/scene/scene_loader.cpp", "Scene::build", "camera")],
}

HEADER_RE = re.compile(r"^\s*// Keys of the `([^`]+)` ([^:(]+?)\s*(?:\([^)]*\))?\s*:\s*(.*)$")
ROW_RE = re.compile(r"^\s*//\s*(\|.*\|)\s*$")
GETTERS = r"get[A-Z]\w*|has|child|optionalChild|failAt"
KEYED_CALL_RE = re.compile(r"(?:\b([A-Za-z_]\w*)\s*(?:\.|->)\s*)?\b(" + GETTERS + r")\s*\(\s*\"([^\"\\]*)\"")
CHILD_VAR_RE = re.compile(
    r"\b([A-Za-z_]\w*)\s*=\s*\*?\s*([A-Za-z_]\w*)\s*(?:\.|->)\s*(?:child|optionalChild)\s*\(\s*\"([^\"\\]*)\"\s*\)")
ELEMENT_VAR_RE = re.compile(r"\bfor\s*\([^:;()]*?\b([A-Za-z_]\w*)\s*:\s*([A-Za-z_]\w*)\s*(?:\.|->)\s*elements\s*\(\s*\)\s*\)")
CALL_RE = re.compile(r"(\.|->)?\s*\b((?:[A-Za-z_]\w*::)*[A-Za-z_]\w*)\s*\(")
DEFINITION_RE = re.compile(r"\b((?:[A-Za-z_]\w*::)*~?[A-Za-z_]\w*)\s*\(")
KEYWORDS = {"if", "for", "while", "switch", "catch", "return", "sizeof", "decltype", "static_cast", "alignof",
            "reinterpret_cast", "const_cast", "dynamic_cast", "noexcept", "throw", "new", "delete", "operator"}


class Failure(Exception):
    pass


# ---------------------------------------------------------------------------
# C++ text

def strip_comments(text):
    """The text with every comment blanked (newlines kept), strings left as they are."""
    out = list(text)
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            for k in range(i, j):
                out[k] = " "
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            for k in range(i, j):
                if out[k] != "\n":
                    out[k] = " "
            i = j
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                i += 1
                continue
            end = text.find(")" + m.group(1) + '"', i)
            i = n if end < 0 else end + len(m.group(1)) + 2
        elif c == '"' or (c == "'" and not (i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum())):
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            i = j + 1
        else:
            i += 1
    return "".join(out)


def matching(text, open_at, opening="{", closing="}"):
    """The index just past the bracket that closes the one at open_at (in comment-free text)."""
    depth, i, n = 0, open_at, len(text)
    while i < n:
        c = text[i]
        if c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            i = j + 1
            continue
        if c == opening:
            depth += 1
        elif c == closing:
            depth -= 1
            if depth == 0:
                return i + 1
        i += 1
    raise Failure(f"unbalanced '{opening}' at offset {open_at}")


def split_args(args):
    """Top-level comma-separated parts of an argument or parameter list."""
    parts, depth, cur = [], 0, ""
    for i, c in enumerate(args):
        near = args[i - 1:i] + args[i + 1:i + 2]
        if c in "<>" and (c in near or "-" in near or "=" in near):
            pass  # ->, <<, >>, <=, >=: an operator, no template's bracket
        elif c in "([{<":
            depth += 1
        elif c in ")]}>":
            depth -= 1
        if c == "," and depth == 0:
            parts.append(cur)
            cur = ""
        else:
            cur += c
    if cur.strip():
        parts.append(cur)
    return [p.strip() for p in parts]


class Function:
    def __init__(self, path, name, start, body_start, body_end, params):
        self.path, self.name = path, name
        self.start, self.body_start, self.body_end = start, body_start, body_end
        self.params = params  # position -> the name of a SceneNode parameter

    @property
    def short(self):
        return self.name.split("::")[-1]

    def __repr__(self):
        return f"{self.path}:{self.name}"


def functions_of(path, code):
    """The function definitions in comment-free code that take a SceneNode."""
    found = []
    for m in DEFINITION_RE.finditer(code):
        name = m.group(1)
        if name.split("::")[-1] in KEYWORDS:
            continue
        open_paren = m.end() - 1
        try:
            close = matching(code, open_paren, "(", ")")
        except Failure:
            continue
        rest = re.match(r"\s*(?:const\s*)?(?:noexcept\s*)?(?:override\s*)?(?::[^;{}]*)?\{", code[close:])
        if not rest or "SceneNode" not in code[open_paren:close]:
            continue
        params = {}
        for pos, p in enumerate(split_args(code[open_paren + 1:close - 1])):
            pm = re.match(r"(?:const\s+)?SceneNode\s*&\s*([A-Za-z_]\w*)$", p)
            if pm:
                params[pos] = pm.group(1)
        if not params:
            continue
        body_start = close + rest.end() - 1
        found.append(Function(path, name, m.start(), body_start, matching(code, body_start), params))
    return found


# ---------------------------------------------------------------------------
# Key tables in the source

class Table:
    def __init__(self, path, line, name, kind, rows, end):
        self.path, self.line, self.name, self.kind = path, line, name, kind
        self.rows = rows  # [(key, default, range, meaning)]
        self.end = end  # offset in the file just past the table
        self.functions = []

    @property
    def id(self):
        return f"{self.name} {self.kind}"

    @property
    def keys(self):
        return [r[0] for r in self.rows]

    def where(self):
        return f"{self.path}:{self.line}: `{self.name}` {self.kind}"


def cells(row):
    return [c.strip() for c in row.strip().strip("|").split("|")]


def parse_tables(path, text):
    tables, lines, offset = [], text.split("\n"), 0
    starts = []
    for line in lines:
        starts.append(offset)
        offset += len(line) + 1
    i = 0
    while i < len(lines):
        m = HEADER_RE.match(lines[i])
        if not m:
            if ROW_RE.match(lines[i]) and cells(ROW_RE.match(lines[i]).group(1))[:1] == ["key"] and \
                    (i == 0 or not HEADER_RE.match(lines[i - 1])):
                raise Failure(f"{path}:{i + 1}: a key table without its `// Keys of the `NAME` KIND:` line")
            i += 1
            continue
        name, kind, rest = m.group(1), m.group(2).strip(), m.group(3).strip()
        header_line = i + 1
        rows, i = [], i + 1
        if rest:
            if rest.rstrip(".").lower() != "none":
                raise Failure(f"{path}:{header_line}: after the colon only `none.` may follow, got '{rest}'")
        else:
            table = []
            while i < len(lines) and ROW_RE.match(lines[i]):
                table.append(cells(ROW_RE.match(lines[i]).group(1)))
                i += 1
            if len(table) < 2 or [c.lower() for c in table[0]] != COLUMNS or \
                    not all(re.fullmatch(r":?-+:?", c) for c in table[1]):
                raise Failure(f"{path}:{header_line}: `{name}` {kind}: the table must follow, with the columns "
                              f"| {' | '.join(COLUMNS)} | and a |---| line")
            for n, row in enumerate(table[2:]):
                if len(row) != len(COLUMNS):
                    raise Failure(f"{path}:{header_line + 3 + n}: `{name}` {kind}: a row of {len(row)} cells, "
                                  f"not {len(COLUMNS)}")
                if not re.fullmatch(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)*", row[0]):
                    raise Failure(f"{path}:{header_line + 3 + n}: `{name}` {kind}: '{row[0]}' is no key")
                rows.append(tuple(row))
        end = starts[i] if i < len(lines) else len(text)
        keys = [r[0] for r in rows]
        for k in keys:
            if keys.count(k) > 1:
                raise Failure(f"{path}:{header_line}: `{name}` {kind}: the key `{k}` is listed twice")
        tables.append(Table(path, header_line, name, kind, rows, end))
    return tables


# ---------------------------------------------------------------------------
# Keys the code reads

class Source:
    def __init__(self, paths):
        self.text, self.code, self.functions = {}, {}, []
        for path in paths:
            self.text[path] = (ROOT / path).read_text()
            self.code[path] = strip_comments(self.text[path])
            self.functions += functions_of(path, self.code[path])

    def named(self, path, name):
        return [f for f in self.functions if f.path == path and f.name == name]

    def resolve(self, caller, name, method):
        """The functions a call may reach: by qualified name, else the same file's, else a unique one."""
        if "::" in name:
            return [f for f in self.functions if f.name == name or f.name.endswith("::" + name)]
        same = [f for f in self.functions if f.short == name and f.path == caller.path and not method]
        if same:
            return same
        every = [f for f in self.functions if f.short == name]
        return every if len(every) == 1 else []

    def keys_read(self, function, param_path, owned, strict, seen=None):
        """{key path: [where]} read in function, its SceneNode parameter standing for param_path.

        param_path maps parameter positions to key paths ('' the plugin's node)."""
        seen = set() if seen is None else seen
        if (function.path, function.name, tuple(sorted(param_path.items()))) in seen:
            return {}
        seen.add((function.path, function.name, tuple(sorted(param_path.items()))))
        code = self.code[function.path]
        body = code[function.body_start:function.body_end]
        line0 = code.count("\n", 0, function.body_start) + 1
        nodes = {function.params[p]: path for p, path in param_path.items()}
        events = []
        for m in CHILD_VAR_RE.finditer(body):
            events.append((m.start(), "var", m))
        for m in ELEMENT_VAR_RE.finditer(body):
            events.append((m.start(), "elements", m))
        for m in KEYED_CALL_RE.finditer(body):
            events.append((m.start(), "key", m))
        for m in CALL_RE.finditer(body):
            events.append((m.start(), "call", m))
        events.sort(key=lambda e: (e[0], e[1] != "key"))
        found = {}

        def add(key, line):
            found.setdefault(key, []).append(f"{function.path}:{line}")

        def join(prefix, key):
            return key if prefix == "" else prefix + "." + key

        for pos, what, m in events:
            line = line0 + body.count("\n", 0, pos)
            if what == "var":
                var, receiver, key = m.groups()
                if receiver in nodes:
                    nodes[var] = join(nodes[receiver], key)
                else:
                    nodes.pop(var, None)
            elif what == "elements":
                var, receiver = m.groups()
                if receiver in nodes:
                    nodes[var] = nodes[receiver] + "[]"
                else:
                    nodes.pop(var, None)
            elif what == "key":
                receiver, _, key = m.groups()
                if receiver in nodes:
                    add(join(nodes[receiver], key), line)
                elif strict:
                    raise Failure(f"{function.path}:{line}: {function.name} reads '{key}' from "
                                  f"'{receiver or '(no object)'}', which this script cannot trace to the "
                                  f"plugin's node; read it from the node or from a child of it")
            else:
                method, name = m.group(1), m.group(2)
                if name.split("::")[-1] in KEYWORDS or re.fullmatch(GETTERS, name.split("::")[-1]):
                    continue
                args_start = m.end() - 1
                try:
                    args = split_args(body[args_start + 1:matching(body, args_start, "(", ")") - 1])
                except Failure:
                    continue
                passed = {i: nodes[a] for i, a in enumerate(args) if a in nodes}
                if not passed:
                    continue
                for callee in self.resolve(function, name, method):
                    if callee in owned:
                        continue  # checked against a table of its own
                    mapping = {i: p for i, p in passed.items() if i in callee.params}
                    if mapping:
                        for k, w in self.keys_read(callee, mapping, owned, strict, seen).items():
                            found.setdefault(k, []).extend(w)
        return found


def function_below(source, table):
    """The SceneNode-taking function whose definition directly follows a table."""
    code = source.code[table.path]
    following = [f for f in source.functions if f.path == table.path and f.start >= table.end]
    if following:
        f = min(following, key=lambda f: f.start)
        between = code[table.end:f.start]
        if not re.search(r"[;{}]", between):
            return f
    raise Failure(f"{table.where()}: no function that takes a SceneNode directly below the table")


def check_source(source, tables, verbose=False):
    """The key tables against the code; returns the list of problems."""
    problems = []
    for t in tables:
        if t.path.endswith(".h"):
            cpp = t.path[:-2] + ".cpp"
            t.functions = [f for f in source.functions if f.path == cpp and f.short == "read"]
            if not t.functions:
                problems.append(f"{t.where()}: a table in a header covers the `read` functions of {cpp}; "
                                f"there are none")
        else:
            t.functions = [function_below(source, t)]
    owned = {f for t in tables for f in t.functions}
    # tables over one function are checked together
    groups = {}
    for t in tables:
        groups.setdefault(tuple(sorted(map(repr, t.functions))), []).append(t)
    for group in groups.values():
        functions = group[0].functions
        if not functions:
            continue
        read, readers = {}, list(functions)
        for f in functions:
            for p in f.params:
                for k, w in source.keys_read(f, {p: ""}, owned, strict=True).items():
                    read.setdefault(k, []).extend(w)
        for t in group:
            for (path, fname, prefix) in EXTRA_READERS.get((t.name, t.kind), []):
                extra = source.named(path, fname)
                if not extra:
                    problems.append(f"{t.where()}: EXTRA_READERS names {fname} in {path}, which is not there")
                readers += extra
                for f in extra:
                    for p in f.params:
                        for k, w in source.keys_read(f, {p: ""}, owned, strict=False).items():
                            if k.startswith(prefix + "."):
                                read.setdefault(k[len(prefix) + 1:], []).extend(w)
        listed = {k: t for t in group for k in t.keys}
        names = " and ".join(f"`{t.name}` {t.kind}" for t in group)
        in_code = " and ".join(f"{f.name} ({f.path})" for f in readers)
        if verbose:
            print(f"{names}: {in_code} reads {', '.join(sorted(read)) or 'nothing'}")
        for k in sorted(read):
            if k not in listed and k != "type":
                problems.append(f"{group[0].path}:{group[0].line}: {names}: {in_code} reads the key `{k}` "
                                f"({read[k][0]}), which the table lacks: add a row for it")
        for t in group:
            for k in t.keys:
                if k not in read:
                    problems.append(f"{t.where()}: the table lists `{k}`, which {in_code} never reads: "
                                    f"remove the row, or read the key")
    return problems


# ---------------------------------------------------------------------------
# The doc

MARKER_RE = re.compile(r"^<!-- keys: (.+?) -->\s*$")
END_MARKER = "<!-- end keys -->"


def plugins_of(tables):
    """(name, kind) -> (rows, the source tables), in the order of the files."""
    plugins = {}
    for t in tables:
        rows, srcs = plugins.setdefault(t.id, ([], []))
        srcs.append(t)
        for r in t.rows:
            if r[0] in [x[0] for x in rows]:
                raise Failure(f"{t.where()}: the key `{r[0]}` is also in another table of `{t.name}` {t.kind}")
            rows.append(r)
    return plugins


def doc_meaning(meaning):
    return re.sub(r"\bextension\b", "**extension**", meaning)


def row(cells):
    return "|" + "|".join(f" {c} " if c else " " for c in cells) + "|"


def generate(ids, plugins):
    """The markdown table for a marker naming these plugins."""
    several = len(ids) > 1
    out = [row((["type"] if several else []) + COLUMNS), "|" + "---|" * (len(COLUMNS) + several)]
    for pid in ids:
        rows = plugins[pid][0]
        name = ["`" + pid.split(" ", 1)[0] + "`"] if several else []
        if not rows:
            out.append(row(name + ["none", "", "", ""]))
        for n, (k, d, r, m) in enumerate(rows):
            out.append(row((name if n == 0 else [""] * several) + [f"`{k}`", d, r, doc_meaning(m)]))
    return out


def normal(cell):
    return " ".join(cell.replace("`", "").replace("*", "").split())


def doc_rows(lines, several):
    """(type, key, default, range, meaning) of a marked table as it stands."""
    rows, kind = [], None
    for line in lines:
        if not line.strip().startswith("|"):
            continue
        c = [normal(x) for x in cells(line)]
        if all(re.fullmatch(r":?-+:?", x) for x in c) or c[:2] in (["key", "default"], ["type", "key"]):
            continue
        if several:
            if len(c) != 5:
                return None
            kind = c[0] or kind
            rows.append(tuple([kind] + c[1:]))
        else:
            if len(c) != 4:
                return None
            rows.append(tuple([""] + c))
    return rows


def check_doc(doc_text, plugins, write):
    """Problems of the doc's marked tables, and the doc with them regenerated."""
    problems, out, lines = [], [], doc_text.split("\n")
    placed, i = {}, 0
    while i < len(lines):
        m = MARKER_RE.match(lines[i])
        if not m:
            if lines[i].strip() == END_MARKER:
                problems.append(f"{DOC}:{i + 1}: `{END_MARKER}` without its opening marker")
            out.append(lines[i])
            i += 1
            continue
        start = i
        ids = [" ".join(x.split()) for x in m.group(1).split(",")]
        j = i + 1
        while j < len(lines) and lines[j].strip() != END_MARKER and not MARKER_RE.match(lines[j]):
            j += 1
        if j == len(lines) or lines[j].strip() != END_MARKER:
            raise Failure(f"{DOC}:{start + 1}: `{lines[start]}` has no `{END_MARKER}` after it")
        unknown = [x for x in ids if x not in plugins]
        for x in unknown:
            problems.append(f"{DOC}:{start + 1}: the marker names `{x}`, which no source table is "
                            f"(known: {', '.join(sorted(plugins))})")
        for x in ids:
            if x in placed:
                problems.append(f"{DOC}:{start + 1}: `{x}` has a table at line {placed[x]} already")
            placed.setdefault(x, start + 1)
        known = [x for x in ids if x in plugins]
        generated = generate(known, plugins) if known else []
        out.append(lines[start])
        out += generated if (write and known) else lines[start + 1:j]
        out.append(lines[j])
        if known:
            problems += compare(lines[start + 1:j], generated, known, plugins, start + 1, len(ids) > 1)
        i = j + 1
    for pid, (rows, srcs) in plugins.items():
        if pid not in placed:
            problems.append(f"{DOC}: `{pid}` ({srcs[0].path}) has no table; add `<!-- keys: {pid} -->` and "
                            f"`{END_MARKER}` where its section is")
    return problems, "\n".join(out)


def compare(have_lines, want_lines, ids, plugins, line, several):
    where = f"{DOC}:{line}: {', '.join(ids)}"
    have, want = doc_rows(have_lines, several), doc_rows(want_lines, several)
    if have is None:
        return [f"{where}: the marked table does not have the columns of a generated one"]
    problems = []
    have_keys = {(r[0], r[1]): r for r in have}
    want_keys = {(r[0], r[1]): r for r in want}
    label = lambda k: f"`{k[1]}`" + (f" of `{k[0]}`" if several else "")
    for k in want_keys:
        if k not in have_keys:
            problems.append(f"{where}: the doc lacks the key {label(k)}")
    for k in have_keys:
        if k not in want_keys:
            problems.append(f"{where}: the doc lists the key {label(k)}, which the source tables do not")
    for k in want_keys:
        if k in have_keys:
            for col, name in ((2, "default"), (3, "range"), (4, "meaning")):
                if have_keys[k][col] != want_keys[k][col]:
                    problems.append(f"{where}: {label(k)}: {name} '{have_keys[k][col]}' in the doc, "
                                    f"'{want_keys[k][col]}' in the source")
    if not problems and [r[:2] for r in have] != [r[:2] for r in want]:
        problems.append(f"{where}: the keys are in another order than in the source tables")
    return problems


# ---------------------------------------------------------------------------

def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--write", action="store_true", help=f"rewrite {DOC}'s marked tables from the source tables")
    parser.add_argument("--verbose", action="store_true", help="print the keys each plugin's code reads")
    args = parser.parse_args()
    try:
        paths = sorted(str(p.relative_to(ROOT)) for d in SOURCE_DIRS for p in (ROOT / d).rglob("*")
                       if p.suffix in (".cpp", ".h") and p.is_file())
        source = Source(paths)
        tables = [t for p in paths for t in parse_tables(p, source.text[p])]
        if not tables:
            raise Failure("no key tables found")
        problems = check_source(source, tables, args.verbose)
        plugins = plugins_of(tables)
        doc_path = ROOT / DOC
        doc_text = doc_path.read_text()
        doc_problems, new_doc = check_doc(doc_text, plugins, args.write)
        if args.write:
            if new_doc != doc_text:
                doc_path.write_text(new_doc)
                print(f"check_scene_keys: rewrote the key tables of {DOC}")
            doc_problems, _ = check_doc(new_doc, plugins, False)
        problems += doc_problems
    except Failure as e:
        problems = [str(e)]
    if problems:
        for p in problems:
            print(p, file=sys.stderr)
        print(f"check_scene_keys: {len(problems)} problem(s). The key tables above each plugin's create() are "
              f"the reference and must list what the code reads; regenerate {DOC}'s tables from them with "
              f"`python3 scripts/check_scene_keys.py --write`.", file=sys.stderr)
        return 1
    print(f"check_scene_keys: {len(tables)} key tables agree with the code and {DOC}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
