#!/usr/bin/env python3
"""The project's check of function length: fails when a C++ function under the given folders is
longer than the limit (default 120 lines, the style guide's), unless it is listed in the
exceptions file (default scripts/long_functions_allowed.txt: one `path function` a line, `#`
comments), which is meant to become empty. An exception that is no longer over the limit is
reported too (remove it), so the list only shrinks.

Usage: scripts/long_functions.py [--max N] [--allowed FILE] [FOLDER...]
       (folders relative to the project's root; default: shadowvol occ_bridge render cli)
A function is a brace block whose header ends in ')' (optionally const/noexcept/override/-> type);
lambdas inside a function count toward it. Exit status 1 when a function not listed is over the
limit or a listed one is not (scripts/test.sh runs it first).
"""
import os, re, sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def strip_code(line):
    """The line without string and character literals and // comments."""
    return re.sub(r'"(\\.|[^"\\])*"|\'(\\.|[^\'\\])*\'|//.*', "", line)


def is_function_header(h):
    last = h.split("\n")[-1] if h else ""
    return (bool(re.search(r"\)\s*(const|noexcept|override|final|->[^;]*)?\s*$", h))
            and not re.match(r"(namespace|struct|class|enum|union)\b", h)
            and not re.search(r"\b(if|for|while|switch|catch)\s*\(", last))


def function_name(h):
    """The name before the parameter list of a header (`a::b::name(...)` gives `name`)."""
    m = re.search(r"([A-Za-z_~][A-Za-z0-9_:~]*)\s*\(", h)
    return m.group(1).split("::")[-1] if m else "?"


def functions(path):
    """(first line, length, name) of every outermost function of a C++ file."""
    text = open(path, errors="replace").read()
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    head, stack, start, name = "", [], None, ""
    for i, line in enumerate(text.split("\n")):
        for ch in strip_code(line):
            if ch == "{":
                h = head.strip()
                opens = is_function_header(h) and start is None
                stack.append((opens, i))
                if opens:
                    start, name = i, function_name(h)
                head = ""
            elif ch == "}":
                if stack:
                    opened, first = stack.pop()
                    if opened:
                        yield first + 1, i - first + 1, name
                        start = None
                head = ""
            elif ch == ";":
                head = ""
            else:
                head += ch
        head += "\n"


def read_allowed(path):
    allowed = set()
    if os.path.exists(path):
        for line in open(path):
            line = line.split("#", 1)[0].strip()
            if line:
                p, fn = line.split()
                allowed.add((p, fn))
    return allowed


def main(argv):
    limit, allowed_file, folders = 120, os.path.join(HERE, "long_functions_allowed.txt"), []
    while argv:
        a = argv.pop(0)
        if a == "--max":
            limit = int(argv.pop(0))
        elif a == "--allowed":
            allowed_file = argv.pop(0)
        else:
            folders.append(a)
    folders = folders or ["shadowvol", "occ_bridge", "render", "cli"]
    allowed = read_allowed(allowed_file)
    over, seen = [], set()
    for root in folders:
        for dirpath, _, files in os.walk(os.path.join(ROOT, root)):
            for f in sorted(files):
                if f.endswith((".cpp", ".cc", ".h", ".hpp")):
                    p = os.path.join(dirpath, f)
                    rel = os.path.relpath(p, ROOT)
                    for line, n, name in functions(p):
                        if n > limit:
                            seen.add((rel, name))
                            if (rel, name) not in allowed:
                                over.append((n, rel, line, name))
    for n, p, line, name in sorted(over, reverse=True):
        print(f"{p}:{line}: {name}: {n} lines (limit {limit}; split it along its step headings)")
    stale = sorted(a for a in allowed if a not in seen and a[0].split("/")[0] in folders)
    for p, name in stale:
        print(f"{allowed_file}: '{p} {name}' is no longer over {limit} lines: remove it from the list")
    return 1 if over or stale else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
