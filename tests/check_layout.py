#!/usr/bin/env python3
"""The house rules of the source tree (README.md, "Layout"), checked by CTest (test layout.rules).

1. Includes: each folder includes project headers only from the folders it may use:
     common     nothing of the project
     sim        common
     models     common
     detector   common, models            (never sim, scenarios, harness: it must run on real scans)
     scenarios  common, sim
     harness    common, sim, models, detector, scenarios
     ros        common, sim, models, detector, scenarios, harness (bags are a frame source and a
                results writer; storm_node runs a detector)
     reports    common, and of harness only the results' vocabulary (result.hpp, results.hpp,
                scoring.hpp, errors.hpp): reports read results, they never run a detector or the
                simulator
     cli        everything above
   harness/clients/ (the example external detector) uses detector and common only.
2. No source file outside tests/ over 400 lines.
3. No function over 80 lines unless the comment right above it says why, starting "Long:".

Usage: check_layout.py [ROOT]   (exit 1 listing every violation)
"""
import os
import re
import sys

MAX_FILE_LINES = 400
MAX_FUNCTION_LINES = 80
FOLDERS = ["common", "sim", "models", "detector", "scenarios", "harness", "reports", "ros", "cli"]
ALLOWED = {
    "common": {"common"},
    "sim": {"common", "sim"},
    "models": {"common", "models"},
    "detector": {"common", "models", "detector"},
    "scenarios": {"common", "sim", "scenarios"},
    "harness": {"common", "sim", "models", "detector", "scenarios", "harness"},
    "reports": {"common", "reports"},
    "ros": {"common", "sim", "models", "detector", "scenarios", "harness", "ros"},
    "cli": set(FOLDERS),
}
REPORTS_MAY_READ = {"harness/result.hpp", "harness/results.hpp", "harness/scoring.hpp", "harness/errors.hpp"}
CLIENTS_MAY_USE = {"common", "detector"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def sources(root):
    for folder in FOLDERS:
        for dirpath, _, files in os.walk(os.path.join(root, folder)):
            for f in sorted(files):
                if f.endswith((".cpp", ".hpp")):
                    yield folder, os.path.relpath(os.path.join(dirpath, f), root)


def include_violations(folder, rel, lines):
    out = []
    clients = rel.startswith("harness" + os.sep + "clients" + os.sep)
    for n, line in enumerate(lines, 1):
        m = INCLUDE.match(line)
        if not m:
            continue
        target = m.group(1)
        top = target.split("/")[0]
        if top not in FOLDERS:
            continue  # a system header, or one of the folder's own by a relative name
        if clients:
            ok = top in CLIENTS_MAY_USE
        elif folder == "reports" and top == "harness":
            ok = target in REPORTS_MAY_READ
        else:
            ok = top in ALLOWED[folder]
        if not ok:
            out.append(f"{rel}:{n}: includes \"{target}\": {folder}/ may not use {top}/ "
                       f"(tests/check_layout.py lists what each folder may use)")
    return out


def strip_code(text):
    """Comments, strings and character literals blanked out, newlines kept (so lines still count)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif c == 'R' and text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + (m.group(1) if m else "") + '"', i)
            end = n if end < 0 else end + len(m.group(1) if m else "") + 2
            out.append('""' + "\n" * text.count("\n", i, end))
            i = end
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


CONTAINER = re.compile(r"\b(namespace|class|struct|union|enum)\b|extern\s*$")
FUNCTION_END = re.compile(r"\)\s*(const)?\s*(noexcept)?\s*(override|final)?\s*(->\s*[\w:<>,\s*&]+)?$")


def functions(code):
    """(first line, last line) of every function body at namespace or class scope."""
    stack = []  # per open brace: "container", "function", "init" or "block"
    header_start = 0
    found = []
    line = 1
    starts = []
    for i, c in enumerate(code):
        if c == "\n":
            line += 1
        elif c in ";{}":
            if c == "{":
                header = code[header_start:i].strip()
                outer = all(s == "container" for s in stack)
                kind = "block"
                if outer and CONTAINER.search(header.split("(")[0]) and "=" not in header.split("(")[0]:
                    kind = "container"
                elif outer and re.search(r"\)\s*:", header) and re.search(r"\w$", header):
                    kind = "init"  # a member's brace initialiser in a constructor's init list
                elif outer and "=" not in re.sub(r"operator\s*\S+\s*\(", "operator(", header.split("(")[0]) and (
                        FUNCTION_END.search(header) or re.search(r"\)\s*:\s*\w", header)):
                    kind = "function"
                stack.append(kind)
                first = line - header.count("\n") if header else line
                starts.append(first)
                if kind == "init":
                    continue  # the header goes on past it
            elif c == "}" and stack:
                kind = stack.pop()
                first = starts.pop()
                if kind == "function":
                    found.append((first, line))
                if kind == "init":
                    continue
            header_start = i + 1
    return found


def function_violations(rel, text, lines):
    out = []
    for first, last in functions(strip_code(text)):
        if last - first + 1 <= MAX_FUNCTION_LINES:
            continue
        above = " ".join(lines[max(0, first - 6):first - 1])
        if "Long:" in above:
            continue
        out.append(f"{rel}:{first}: a function of {last - first + 1} lines (over {MAX_FUNCTION_LINES}): split it, "
                   f"or say why in a comment above it starting \"Long:\"")
    return out


def test_name_violations(rel, text):
    """A Catch2 test name with ';' reaches CTest as two names (CMake's list separator), and each
    then matches no test case: both fail without running anything."""
    out = []
    for m in re.finditer(r'TEST_CASE\(\s*"((?:[^"\\]|\\.)*)"', text):
        if ";" in m.group(1):
            line = text.count("\n", 0, m.start()) + 1
            out.append(f"{rel}:{line}: a test name with ';' (CTest splits it in two): use ',' instead")
    return out


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    problems = []
    files = 0
    for folder, rel in sources(root):
        files += 1
        with open(os.path.join(root, rel), encoding="utf-8") as f:
            text = f.read()
        lines = text.split("\n")
        problems += include_violations(folder, rel, lines)
        if len(lines) - 1 > MAX_FILE_LINES:
            problems.append(f"{rel}: {len(lines) - 1} lines (over {MAX_FILE_LINES}): split it by concept")
        problems += function_violations(rel, text, lines)
    for dirpath, _, names in os.walk(os.path.join(root, "tests")):  # the tests: their names only
        for f in sorted(names):
            if f.endswith(".cpp"):
                path = os.path.join(dirpath, f)
                with open(path, encoding="utf-8") as fh:
                    problems += test_name_violations(os.path.relpath(path, root), fh.read())
    for p in problems:
        print(p)
    print(f"check_layout: {files} files, {len(problems)} violations")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
