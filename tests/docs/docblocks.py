"""The fenced blocks of the docs, their marks, and the checks that need no run (run_docs.py)."""
import glob
import os
import re
import subprocess

SHELL = {"console": "console", "bash": "script", "sh": "script"}
# Blocks that show no command: formats, examples of files, code. Listed, never run.
TEXT = {"text", "json", "yaml", "cmake", "cpp", "python", "xml", "csv"}
MARK = re.compile(r"^\s*<!--\s*doc:\s*(.*?)\s*-->\s*$")
FENCE = re.compile(r"^(\s*)```\s*([A-Za-z0-9_+-]*)\s*$")
KNOWN_MARKS = {"skip", "in-tree", "ros", "stand-ins", "replace", "same-as", "synopsis", "timeout"}


class Block:
    def __init__(self, file, line, lang, lines, marks):
        self.file, self.line, self.lang, self.lines, self.marks = file, line, lang, lines, marks
        self.reason = None
        if "skip" in marks:
            self.kind, self.reason = "skip", marks["skip"]
        elif "synopsis" in marks:
            self.kind = "synopsis"
        elif "same-as" in marks:
            self.kind, self.reason = "same-as", marks["same-as"]
        elif lang in SHELL:
            self.kind = SHELL[lang]
        else:
            self.kind = "text"

    def where(self):
        return f"{self.file}:{self.line}"


# Generated, not written: the committed benchmark report (storm report; its commands are the runs
# that made it, bash reports/make_benchmark.sh). Listed by the test, not read.
GENERATED = ("reports/benchmark/",)


def doc_files(src):
    """README.md, every folder's README.md at any depth and docs/*.md (not CHANGELOG.md: its
    versions are history), outside the build, output and data folders."""
    files = sorted(glob.glob("**/README.md", root_dir=src, recursive=True)) + sorted(glob.glob("docs/*.md", root_dir=src))
    files = [f for f in files if not f.split("/")[0].startswith(("build", "out", "data", "node_modules"))]
    return [f for f in files if not f.startswith(GENERATED)]


def parse_marks(comments, where):
    marks, errors = {}, []
    for c in comments:
        key, _, value = c.partition(" ")
        key = key.rstrip(":")
        if key not in KNOWN_MARKS:
            errors.append(f"{where}: unknown mark '<!-- doc: {c} -->' (allowed: {', '.join(sorted(KNOWN_MARKS))})")
            continue
        if key == "replace":
            marks.setdefault("replace", []).append(value.split(None, 1))
        else:
            marks[key] = value.strip()
    if "skip" in marks and not marks["skip"]:
        errors.append(f"{where}: '<!-- doc: skip -->' needs its reason (it is listed by the test)")
    return marks, errors


def parse(src, rel):
    blocks, errors = [], []
    with open(os.path.join(src, rel), encoding="utf-8") as f:
        text = f.read().split("\n")
    comments, i = [], 0
    while i < len(text):
        m = MARK.match(text[i])
        fence = FENCE.match(text[i])
        if m:
            comments.append(m.group(1))
        elif fence:
            indent, lang, start = fence.group(1), fence.group(2), i + 1
            body, i = [], i + 1
            while i < len(text) and not re.match(r"^\s*```\s*$", text[i]):
                body.append(text[i][len(indent):] if text[i].startswith(indent) else text[i])
                i += 1
            if i == len(text):
                errors.append(f"{rel}:{start}: a fenced block that never closes")
            where = f"{rel}:{start}"
            marks, errs = parse_marks(comments, where)
            errors += errs
            if not lang:
                errors.append(f"{where}: a fenced block without a language: label it console (commands with "
                              f"'$ ' and their output), bash (a script) or text (anything else)")
            elif lang not in SHELL and lang not in TEXT:
                errors.append(f"{where}: unknown block language '{lang}' (allowed: "
                              f"{', '.join(sorted(set(SHELL) | TEXT))})")
            blocks.append(Block(rel, start, lang, body, marks))
            comments = []
        elif text[i].strip():
            comments = []
        i += 1
    return blocks, errors


def collect(src):
    blocks, errors = [], []
    for rel in doc_files(src):
        b, e = parse(src, rel)
        blocks += b
        errors += e
    return blocks, errors


def project_version(src):
    with open(os.path.join(src, "CMakeLists.txt"), encoding="utf-8") as f:
        m = re.search(r"project\(\s*\w+\s+VERSION\s+(\d+\.\d+\.\d+)", f.read())
    return m.group(1)


# Where a version is written down outside CMakeLists.txt: (pattern, how much of the version it names).
VERSION_PATTERNS = [
    (re.compile(r"storm-sil_(\d+\.\d+\.\d+)_"), 3),        # the .deb's file name
    (re.compile(r"find_package\(StormSil (\d+\.\d+(?:\.\d+)?)"), 2),
    (re.compile(r'"storm_version":\s*"([^"]+)"'), 3),      # results.json
    (re.compile(r"^storm (\d+\.\d+\.\d+)[ :]", re.M), 3),  # storm --version, storm --help
    (re.compile(r"storm-sil version (\d+\.\d+\.\d+)"), 3),  # reports
    (re.compile(r"<version>([^<]+)</version>"), 3),         # ros/package.xml
]


def check_versions(src, version):
    files = doc_files(src) + ["tests/install/consumer/CMakeLists.txt", "ros/package.xml"]
    errors = []
    for rel in files:
        with open(os.path.join(src, rel), encoding="utf-8") as f:
            text = f.read()
        for pattern, parts in VERSION_PATTERNS:
            for m in pattern.finditer(text):
                want = ".".join(version.split(".")[:parts])
                if m.group(1) != want:
                    line = text.count("\n", 0, m.start(1)) + 1
                    errors.append(f"{rel}:{line}: version {m.group(1)} where the project is {version} "
                                  f"(CMakeLists.txt's project(VERSION); write {want})")
    with open(os.path.join(src, "CHANGELOG.md"), encoding="utf-8") as f:
        m = re.search(r"^##\s*\[?(\d+\.\d+\.\d+)", f.read(), re.M)
    if m and m.group(1) != version:
        errors.append(f"CHANGELOG.md: its newest entry is {m.group(1)}, the project is {version}")
    return errors


def help_text(storm, words, cache={}):
    key = tuple(words)
    if key not in cache:
        r = subprocess.run([storm, *words, "--help"], capture_output=True, text=True, timeout=60)
        cache[key] = r.stdout + r.stderr
    return cache[key]


def check_synopsis(block, storm):
    """Every verb of `storm --help` is in the synopsis, and every flag it shows is in the verb's --help."""
    errors, shown = [], set()
    top = help_text(storm, [])
    verbs = re.findall(r"^  ([a-z]+)\s{2,}", top.split("verbs:")[1].split("examples:")[0], re.M)
    for k, line in enumerate(block.lines):
        words = line.split("#")[0].split()
        if len(words) < 2 or words[0] != "storm" or words[1].startswith("-"):
            continue
        cmd = storm_words(line)
        shown.add(cmd[0])
        text = help_text(storm, cmd)
        own = re.split(r"\[?-- ", line.split("#")[0])[0]  # flags after `--` are another verb's
        for flag in re.findall(r"--[a-z][a-z0-9-]*", own):
            if not re.search(re.escape(flag) + r"\b", text):
                errors.append(f"{block.file}:{block.line + 1 + k}: 'storm {' '.join(cmd)}' has no flag {flag} "
                              f"(storm {' '.join(cmd)} --help)")
    for v in verbs if block.marks.get("synopsis") != "partial" else []:
        if v not in shown:
            errors.append(f"{block.where()}: the synopsis lacks the verb '{v}' that storm --help lists")
    return errors


def check_same_as(block, src):
    """Each line of the block (its trailing # comment dropped) is a line of the named file."""
    path = os.path.join(src, block.marks["same-as"])
    if not os.path.exists(path):
        return [f"{block.where()}: same-as names {block.marks['same-as']}, which does not exist"]
    with open(path, encoding="utf-8") as f:
        have = {ln.strip() for ln in f}
    errors = []
    for k, line in enumerate(block.lines):
        code = line.split("#")[0].strip()
        if code and code not in have:
            errors.append(f"{block.file}:{block.line + 1 + k}: '{code}' is not in {block.marks['same-as']} "
                          f"(the block must show that file's lines)")
    return errors


def storm_words(command):
    """`storm VERB [SUB] ...` -> [VERB] or [VERB, SUB] (scenario and bench have sub-verbs)."""
    words = command.split()
    cmd = words[1:2]
    if cmd and cmd[0] in ("scenario", "bench") and len(words) > 2 and re.fullmatch(r"[a-z]+", words[2]):
        cmd.append(words[2])
    return cmd


def check_inline(src, storm):
    """Every `storm VERB --flag ...` written in the prose: the verb exists and has each flag."""
    top = help_text(storm, [])
    verbs = set(re.findall(r"^  ([a-z]+)\s{2,}", top, re.M))
    errors = []
    for rel in doc_files(src):
        with open(os.path.join(src, rel), encoding="utf-8") as f:
            text = f.read()
        for m in re.finditer(r"`(storm [^`]+)`", text):
            command, line = m.group(1), text.count("\n", 0, m.start()) + 1
            cmd = storm_words(command)
            if not cmd or not re.fullmatch(r"[a-z]+", cmd[0]):
                continue  # `storm --help`, `storm <verb>: <message>`, `storm X.Y.Z`
            line_text = text[text.rfind("\n", 0, m.start()) + 1:text.find("\n", m.end())]
            if cmd[0] not in verbs and "unknown verb" not in line_text:  # docs/bad-input.md shows one
                errors.append(f"{rel}:{line}: `{command}`: storm has no verb '{cmd[0]}' (storm --help)")
                continue
            helptext = help_text(storm, cmd)
            for flag in re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", command):
                if not re.search(re.escape(flag) + r"(?![\w-])", helptext):
                    errors.append(f"{rel}:{line}: `{command}`: 'storm {' '.join(cmd)}' has no flag {flag}")
    return errors
