#!/usr/bin/python3
"""The README's figure examples run as written on a fresh clone: every `graspscope figure` line of
README.md's code blocks, with the README's own commands that make its inputs, run in that order in
an empty folder holding only the source's assets (as a fresh clone's working directory would,
after `make build`).

    /usr/bin/python3 tests/app/readme_figures.py GRASPSCOPE SOURCE_DIR

An input that no README command makes is a failure naming it: a reader could not run the example.
Each figure must exit 0 and write its file: a PNG, an SVG with <text> elements, or a PDF.
"""
import os
import pathlib
import shlex
import subprocess
import sys
import tempfile
import unittest

EXECUTABLE = "build/bin/graspscope"


def readme_commands(readme):
    """The graspscope command lines of the README's indented code blocks, in order, as argv."""
    commands = []
    for line in readme.read_text().splitlines():
        if not line.startswith("    ") or not line.strip().startswith(EXECUTABLE + " "):
            continue
        text = line.strip()
        if "  #" in text:  # a comment after the command
            text = text[:text.index("  #")]
        commands.append(shlex.split(text))
    return commands


def option_values(argv, name):
    return [argv[i + 1] for i, a in enumerate(argv[:-1]) if a == name]


class ReadmeFigures(unittest.TestCase):
    def test_every_figure_example_runs_as_written(self):
        commands = readme_commands(SOURCE / "README.md")
        figures = [c for c in commands if c[1] == "figure"]
        self.assertGreaterEqual(len(figures), 3, "the README shows figure examples")
        producers = [c for c in commands if c[1] != "figure" and option_values(c, "--out")]
        needed = []
        for figure in figures:
            for path in option_values(figure, "--in"):
                maker = next((c for c in producers
                              if any(pathlib.PurePath(path).is_relative_to(out) for out in option_values(c, "--out"))),
                             None)
                self.assertIsNotNone(maker, f"{shlex.join(figure)}: nothing in the README makes {path}")
                if maker not in needed:
                    needed.append(maker)
        needed.sort(key=commands.index)  # as the README runs them
        with tempfile.TemporaryDirectory() as root:
            work = pathlib.Path(root)
            os.symlink(SOURCE / "assets", work / "assets")
            for argv in needed + figures:
                with self.subTest(command=shlex.join(argv)):
                    run = subprocess.run([str(GRASPSCOPE)] + argv[1:], cwd=work, capture_output=True,
                                         text=True, timeout=240)
                    self.assertEqual(run.returncode, 0, run.stderr)
                    if argv[1] != "figure":
                        continue
                    out = work / option_values(argv, "--out")[0]
                    data = out.read_bytes()
                    suffix = out.suffix.lower()
                    if suffix == ".png":
                        self.assertTrue(data.startswith(b"\x89PNG\r\n\x1a\n"))
                    elif suffix == ".svg":
                        self.assertIn(b"<text ", data)
                    else:
                        self.assertEqual(suffix, ".pdf")
                        self.assertTrue(data.startswith(b"%PDF-"))


if __name__ == "__main__":
    GRASPSCOPE = pathlib.Path(sys.argv[1]).resolve()
    SOURCE = pathlib.Path(sys.argv[2]).resolve()
    unittest.main(argv=sys.argv[:1], verbosity=2)
