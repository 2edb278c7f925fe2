#!/usr/bin/env python3
"""The docs' test, tested (CTest docs.selftest): the output matching, the block parsing and marks,
the version check, and a block run end to end in a throw-away tree."""
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docblocks  # noqa: E402
import docrun  # noqa: E402


class Matching(unittest.TestCase):
    def test_exact_lines_and_times(self):
        self.assertIsNone(docrun.match_lines(["a 1.37 ms per scan, real-time factor 73x (wall 0.82 s)"],
                                             ["a 12.5 ms per scan, real-time factor 9x (wall 3 s)"]))
        # numbers that are not times must match to the digit
        self.assertEqual(docrun.match_lines(["storm | 1.00* 0.87"], ["storm | 1.00* 0.88"]), 0)
        self.assertEqual(docrun.match_lines(["60.0 s simulated"], ["61.0 s simulated"]), 0)

    def test_ellipsis_lines(self):
        actual = ["head", "x", "y", "tail"]
        self.assertIsNone(docrun.match_lines(["head", "...", "tail"], actual))
        self.assertIsNone(docrun.match_lines(["...", "x", "...", "tail"], actual))
        self.assertIsNone(docrun.match_lines(["head", "...", "x", "y", "...", "tail"], actual))
        self.assertEqual(docrun.match_lines(["head", "tail"], actual), 1)      # nothing elided silently
        self.assertEqual(docrun.match_lines(["...", "y", "x", "..."], actual), 2)  # order kept
        self.assertEqual(docrun.match_lines(["head", "...", "z"], actual), 2)
        self.assertEqual(docrun.match_lines(["head", "x", "y", "tail", "more"], actual), 4)
        self.assertEqual(docrun.match_lines(["head"], actual), 1)              # the rest is unshown

    def test_inline_ellipsis_and_escaping(self):
        self.assertIsNone(docrun.match_lines(["[ INFO] [...]: done (... ms each)"],
                                             ["[ INFO] [1798.5]: done (5.12 ms each)"]))
        self.assertEqual(docrun.match_lines(["a.b (c)"], ["aXb (c)"]), 0)

    def test_output_cleanup(self):
        self.assertEqual(docrun.output_lines("\n\x1b[0m[ INFO] x\x1b[0m  \r\nA\rB\n\n"), ["[ INFO] x", "A", "B"])


class Parsing(unittest.TestCase):
    def parse(self, text):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "X.md"), "w") as f:
                f.write(text)
            return docblocks.parse(d, "X.md")

    def test_kinds_marks_and_errors(self):
        blocks, errors = self.parse("<!-- doc: skip no robot here -->\n```bash\nrobot\n```\n\n"
                                    "```console\n$ echo a \\\n  b\na b\n```\n"
                                    "```\nunlabelled\n```\n<!-- doc: frobnicate -->\n```text\nx\n```\n"
                                    "<!-- doc: skip -->\n```bash\ny\n```\n")
        self.assertEqual([b.kind for b in blocks], ["skip", "console", "text", "text", "skip"])
        self.assertEqual(blocks[0].reason, "no robot here")
        self.assertEqual(blocks[1].line, 6)
        self.assertEqual(docrun.split_console(blocks[1]), (["echo a  b"], ["a b"]))
        self.assertEqual(len(errors), 3, errors)  # the unlabelled block, the unknown mark, a skip without reason
        self.assertIn("X.md:11: a fenced block without a language", errors[0])

    def test_a_mark_belongs_to_the_next_block_only(self):
        blocks, _ = self.parse("<!-- doc: in-tree -->\nsome prose\n```bash\ntrue\n```\n")
        self.assertEqual(blocks[0].marks, {})


class Versions(unittest.TestCase):
    def test_stale_versions_are_named(self):
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "tests/install/consumer"))
            os.makedirs(os.path.join(d, "ros"))
            files = {"CMakeLists.txt": "project(x VERSION 1.2.3 LANGUAGES CXX)\n",
                     "README.md": "a\n`storm-sil_1.2.0_amd64.deb` and find_package(StormSil 1.2 REQUIRED)\n",
                     "CHANGELOG.md": "# Changelog\n## 1.2.3 (today)\n",
                     "tests/install/consumer/CMakeLists.txt": "find_package(StormSil 1.1 REQUIRED)\n",
                     "ros/package.xml": "<version>1.2.3</version>\n"}
            for rel, text in files.items():
                with open(os.path.join(d, rel), "w") as f:
                    f.write(text)
            errors = docblocks.check_versions(d, docblocks.project_version(d))
        self.assertEqual(len(errors), 2, errors)
        self.assertTrue(errors[0].startswith("README.md:2: version 1.2.0"))
        self.assertTrue(errors[1].startswith("tests/install/consumer/CMakeLists.txt:1: version 1.1"))


class Running(unittest.TestCase):
    def run_block(self, text):
        with tempfile.TemporaryDirectory() as src, tempfile.TemporaryDirectory() as build:
            os.makedirs(os.path.join(build, "cli"))
            with open(os.path.join(src, "X.md"), "w") as f:
                f.write(text)
            blocks, errors = docblocks.parse(src, "X.md")
            self.assertEqual(errors, [])
            runner = docrun.Runner(src, build)
            try:
                return [runner.run(b) for b in blocks], os.listdir(src)
            finally:
                runner.close()

    def test_blocks_run_in_order_in_their_own_folder(self):
        results, left = self.run_block("```console\n$ mkdir -p out && echo hi > out/a && cat out/a\nhi\n```\n"
                                       "```console\n$ cat out/a; echo took 3.2 ms\nhi\ntook 1 ms\n```\n")
        self.assertEqual(results, [None, None])
        self.assertEqual(sorted(left), ["X.md"])  # what the blocks wrote stayed in their folder

    def test_wrong_output_a_failing_command_and_a_background_job(self):
        results, _ = self.run_block("```console\n$ echo 1\n2\n```\n```bash\nfalse\ntrue\n```\n"
                                    "```console\n$ sleep 300 &\n$ echo done\ndone\n```\n")
        self.assertIn("first unmatched doc line 1: '2'", results[0])
        self.assertIn("exited 1", results[1])
        self.assertIsNone(results[2])  # and the sleep was ended with its block


if __name__ == "__main__":
    unittest.main()
