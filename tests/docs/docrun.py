"""Runs the docs' shell blocks and matches what they print against what the docs show (run_docs.py).

Each Markdown file gets a folder of its own, like a new user's working copy: its top-level entries
are links to the source tree's, `build` a link to the built tree, and what the commands write
(out/, top.png) lands in that folder, which is removed at the end. Blocks of one file run in order
in it, so a block may use what an earlier one wrote. A block runs as one bash script (cd and
variables last to its end), with the built `storm` first on PATH; a command that exits non-zero
fails the block. Background commands (`cmd &`) and everything they started are ended with the
block (SIGTERM, then SIGKILL, to the block's whole process group).
"""
import os
import re
import shutil
import signal
import socket
import subprocess
import tempfile
import time

# Output that varies from run to run or machine to machine: matched as any number.
VARYING = [r"\d+(?:\.\d+)?(?= ms\b)", r"(?<=real-time factor )\d+(?:\.\d+)?(?=x)",
           r"(?<=wall )\d+(?:\.\d+)?(?= s\b)", r"\d+(?:\.\d+)?(?=x real time)"]
TOKEN = re.compile(r"\.\.\.|" + "|".join(VARYING))
NUMBER = r"\d+(?:\.\d+)?"


def line_regex(expected):
    """An expected output line as a regex: '...' in it matches anything, times match any number."""
    parts, pos = [], 0
    for m in TOKEN.finditer(expected):
        parts.append(re.escape(expected[pos:m.start()]))
        parts.append(".*" if m.group(0) == "..." else NUMBER)
        pos = m.end()
    parts.append(re.escape(expected[pos:]))
    return re.compile("".join(parts))


def match_lines(expected, actual):
    """Glob matching of lines: a line '...' alone matches any number of lines (none too). Returns
    None on a match, else the index of the expected line that could not be matched."""
    regs = [None if e.strip() == "..." else line_regex(e) for e in expected]
    n, m = len(regs), len(actual)
    # ok[i][j]: expected[i:] matches actual[j:]
    ok = [[False] * (m + 1) for _ in range(n + 1)]
    ok[n][m] = True
    for i in range(n - 1, -1, -1):
        for j in range(m, -1, -1):
            if regs[i] is None:
                ok[i][j] = ok[i + 1][j] or (j < m and ok[i][j + 1])
            else:
                ok[i][j] = j < m and regs[i].fullmatch(actual[j]) is not None and ok[i + 1][j + 1]
    if ok[0][0]:
        return None
    # the first expected line no prefix of the output can reach
    reach = {0}
    for i in range(n):
        nxt = set()
        for j in reach:
            if regs[i] is None:
                nxt.update(range(j, m + 1))
            elif j < m and regs[i].fullmatch(actual[j]):
                nxt.add(j + 1)
        if not nxt:
            return i
        reach = nxt
    return n


def split_console(block):
    """A console block's commands ('$ ' lines, a trailing backslash continues) and expected output."""
    commands, expected, k = [], [], 0
    lines = block.lines
    while k < len(lines):
        line = lines[k]
        if line.startswith("$ "):
            cmd = line[2:]
            while cmd.rstrip().endswith("\\") and k + 1 < len(lines):
                k += 1
                cmd = cmd.rstrip()[:-1] + " " + lines[k].strip()
            commands.append(cmd)
        else:
            expected.append(line.rstrip())
        k += 1
    return commands, expected


ANSI = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]|\x1b\][^\x07]*\x07")  # colours and window titles


def output_lines(text):
    text = ANSI.sub("", text)
    lines = [ln.rstrip() for ln in re.split(r"\r\n|\n|\r", text)]
    while lines and not lines[0]:
        lines.pop(0)
    while lines and not lines[-1]:
        lines.pop()
    return lines


def script_for(block, commands):
    """One bash script: each command, then its exit status checked (not for `cmd &`)."""
    out = ["set -u"]
    for k, cmd in enumerate(commands):
        out.append(cmd)
        if not re.search(r"&\s*(#.*)?$", cmd):
            out.append(f'__rc=$?; if [ $__rc -ne 0 ]; then echo "[run_docs] command {k + 1} exited $__rc" >&2; '
                       f'exit 100; fi')
    return "\n".join(out) + "\n"


class Runner:
    def __init__(self, src, build):
        self.src, self.build = src, build
        self.tmp = tempfile.mkdtemp(prefix="storm-docs.")
        self.homes = {}

    def close(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def home(self, rel):
        """The working folder of one Markdown file: links to the source tree's entries, build -> BUILD."""
        if rel not in self.homes:
            home = os.path.join(self.tmp, rel.replace("/", "_"))
            os.makedirs(os.path.join(home, ".doc-tmp"))
            for entry in os.listdir(self.src):
                if entry in ("out", "data", ".git") or entry.startswith("build"):
                    continue
                os.symlink(os.path.join(self.src, entry), os.path.join(home, entry))
            os.symlink(self.build, os.path.join(home, "build"))
            self.homes[rel] = home
        return self.homes[rel]

    def environment(self, block, home):
        env = dict(os.environ)
        doc_tmp = os.path.join(home, ".doc-tmp")
        path = [os.path.join(self.build, "cli")]
        if "stand-ins" in block.marks:
            path.insert(0, os.path.join(self.src, "tests", "docs", "stand-ins", block.marks["stand-ins"]))
        env.update(PATH=":".join(path + [env.get("PATH", "/usr/bin:/bin")]), DOC_TMP=doc_tmp,
                   DOC_SOURCE=self.src, DOC_BUILD=self.build, STORM_BUILD_DIR=self.build, LC_ALL="C.UTF-8")
        if "ros" in block.marks:  # a master of its own, on a free port of 127.0.0.1
            with socket.socket() as s:
                s.bind(("127.0.0.1", 0))
                port = s.getsockname()[1]
            env.update(ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_IP="127.0.0.1", ROS_HOSTNAME="127.0.0.1",
                       ROS_HOME=os.path.join(doc_tmp, "ros_home"), ROS_LOG_DIR=os.path.join(doc_tmp, "ros_log"))
        return env

    def run(self, block):
        home = self.src if "in-tree" in block.marks else self.home(block.file)
        if block.kind == "console":
            commands, expected = split_console(block)
        else:  # a script: the first command that fails ends it
            commands, expected = ["set -eo pipefail\n" + "\n".join(block.lines)], None
        for old, new in block.marks.get("replace", []):
            commands = [c.replace(old, new) for c in commands]
        env = self.environment(block, home if home != self.src else self.home(block.file))
        log = os.path.join(self.tmp, f"block-{block.file.replace('/', '_')}-{block.line}.log")
        timeout = float(block.marks.get("timeout", 600))
        with open(log, "w") as out:
            proc = subprocess.Popen(["bash", "-c", script_for(block, commands)], cwd=home, env=env,
                                    stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                    start_new_session=True)
            try:
                rc = proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                rc = None
            end_group(proc.pid)
        with open(log, errors="replace") as f:
            actual = output_lines(f.read())
        if rc is None:
            return failure(block, f"did not finish within {timeout:.0f} s", actual)
        if rc != 0:
            return failure(block, f"exited {rc}", actual)
        if expected is not None:
            bad = match_lines([e for e in trim(expected)], actual)
            if bad is not None:
                shown = trim(expected)
                what = shown[bad] if bad < len(shown) else "(the end of the output)"
                return failure(block, f"prints what the doc does not show; first unmatched doc line "
                               f"{bad + 1}: '{what}'", actual)
        return None


def trim(lines):
    lines = list(lines)
    while lines and not lines[0].strip():
        lines.pop(0)
    while lines and not lines[-1].strip():
        lines.pop()
    return lines


def end_group(pid):
    """SIGTERM to the block's process group, then SIGKILL to what is left."""
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(pid, sig)
        except ProcessLookupError:
            return
        for _ in range(50):
            try:
                os.killpg(pid, 0)
            except ProcessLookupError:
                return
            time.sleep(0.1)


def failure(block, what, actual):
    tail = "\n".join("    | " + ln for ln in actual[-40:])
    return f"{block.where()}: the {block.kind} block {what}; its output (last 40 lines):\n{tail}"
