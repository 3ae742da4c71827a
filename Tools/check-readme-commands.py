#!/usr/bin/python3
"""Keeps the shell commands in README.md (and other Markdown files) honest.

    /usr/bin/python3 Tools/check-readme-commands.py --source . --build build/release [FILE.md ...]

Every command of an indented (4 spaces) or fenced (```) code block is checked without running it:
- `bash SCRIPT` and `/usr/bin/python3 SCRIPT`: the script exists in the source tree;
- `build/release/...` executables: they exist in the build tree (--build stands in for build/release)
  and their `--help` lists every option the command uses, and every key it sets with --set;
- Python tools: `SCRIPT [SUBCOMMAND] --help` lists every option the command uses;
  Tools/janssen_sweep.py also runs with --dry-run on the sweep file the command names;
- `cmake --preset P`, `cmake --build --preset P`, `ctest --preset P`: P is a preset in
  CMakePresets.json;
- every other argument that looks like a path in the source tree (a config file, a sweep file) exists.
  Paths under runs/ and output/ (results of runs) and values of -o/--output are not checked.
Exits 1 and lists every problem if any check fails. CTest runs it as `readme-commands`.
"""

import argparse
import json
import re
import shlex
import subprocess
import sys
from pathlib import Path

PYTHON = "/usr/bin/python3"
RESULT_FOLDERS = ("runs/", "output/", "/tmp/")
OUTPUT_OPTIONS = {"-o", "--output", "--csv"}


def code_lines(markdown):
    """The command lines of the Markdown text's code blocks (indented or fenced), comments removed."""
    lines, fenced = [], False
    for line in markdown.splitlines():
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        if fenced or line.startswith("    "):
            command = line.strip()
            if command and not command.startswith("#"):
                lines.append(command)
    return lines


def strip_comment(command):
    tokens = shlex.split(command, comments=True)
    return tokens


def run_help(arguments, cwd):
    try:
        result = subprocess.run(arguments, cwd=cwd, capture_output=True, text=True, timeout=60)
    except OSError as error:
        return None, str(error)
    return result.stdout + result.stderr, None if result.returncode == 0 else f"exit code {result.returncode}"


class Checker:
    def __init__(self, source, build):
        self.source = source
        self.build = build
        self.problems = []
        self.checked = 0
        self.presets = self.read_presets()
        self.help_cache = {}

    def read_presets(self):
        presets = json.loads((self.source / "CMakePresets.json").read_text())
        return {kind: {p["name"] for p in presets.get(kind, [])}
                for kind in ("configurePresets", "buildPresets", "testPresets")}

    def problem(self, command, text):
        self.problems.append(f"{command}\n    {text}")

    def help_text(self, arguments, command):
        key = tuple(arguments)
        if key not in self.help_cache:
            text, error = run_help(arguments, self.source)
            if error:
                self.problem(command, f"`{' '.join(arguments)}` failed: {error}")
            self.help_cache[key] = text or ""
        return self.help_cache[key]

    def check_options(self, tokens, help_text, command):
        for i, token in enumerate(tokens):
            if token.startswith("-") and len(token) > 1:
                option = token.split("=", 1)[0]
                if not re.search(r"(^|[\s\[,|])" + re.escape(option) + r"($|[\s\],=|])", help_text, re.M):
                    self.problem(command, f"option {option} is not in its --help")
            if token == "--set" and i + 1 < len(tokens):
                key = tokens[i + 1].split("=", 1)[0]
                if not re.search(r"^\s*" + re.escape(key) + r"\s*=", help_text, re.M):
                    self.problem(command, f"config key {key} is not in its --help")

    def check_paths(self, tokens, command, skip_first):
        for i, token in enumerate(tokens[skip_first:], start=skip_first):
            if i > 0 and tokens[i - 1] in OUTPUT_OPTIONS:
                continue
            value = token.split("=", 1)[1] if "=" in token and not token.startswith("-") else token
            if value.startswith("-") or "/" not in value or value.startswith(RESULT_FOLDERS):
                continue
            if value.startswith("build/release/"):
                continue
            if not (self.source / value).exists():
                self.problem(command, f"{value} does not exist in the source tree")

    def check(self, command):
        tokens = strip_comment(command)
        if not tokens:
            return
        self.checked += 1
        program = tokens[0]
        if program == "bash":
            script = tokens[1] if len(tokens) > 1 else ""
            if not (self.source / script).is_file():
                self.problem(command, f"script {script} does not exist")
            self.check_paths(tokens, command, 2)
        elif program in (PYTHON, "python3"):
            if program != PYTHON:
                self.problem(command, f"use {PYTHON} (the python3 on PATH may lack numpy)")
            script = tokens[1] if len(tokens) > 1 else ""
            if not (self.source / script).is_file():
                self.problem(command, f"script {script} does not exist")
                return
            arguments = tokens[2:]
            help_command = [PYTHON, script]
            if arguments and re.fullmatch(r"[a-z][a-z0-9-]*", arguments[0]) and not (self.source / arguments[0]).exists():
                help_command.append(arguments[0])  # a subcommand
            self.check_options(arguments, self.help_text(help_command + ["--help"], command), command)
            self.check_paths(tokens, command, 2)
            if script.endswith("janssen_sweep.py"):
                sweep = [a for a in arguments if not a.startswith("-") and a.endswith((".ini", ".json"))]
                if sweep:
                    dry = [PYTHON, script, sweep[0], "--dry-run", "--build-dir", str(self.build)]
                    self.help_text(dry, command)
        elif program.startswith("build/release/"):
            executable = self.build / program[len("build/release/"):]
            if not executable.is_file():
                self.problem(command, f"{program} is not built ({executable} does not exist)")
                return
            if "Drivers/" in program:
                self.check_options(tokens[1:], self.help_text([str(executable), "--help"], command), command)
            self.check_paths(tokens, command, 1)
        elif program in ("cmake", "ctest"):
            for i, token in enumerate(tokens):
                if token == "--preset" and i + 1 < len(tokens):
                    kind = ("testPresets" if program == "ctest"
                            else "buildPresets" if "--build" in tokens else "configurePresets")
                    if tokens[i + 1] not in self.presets[kind]:
                        self.problem(command, f"{kind[:-1]} {tokens[i + 1]} is not in CMakePresets.json")
            self.check_paths(tokens, command, 1)
        else:
            self.check_paths(tokens, command, 0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--source", type=Path, default=Path(__file__).resolve().parent.parent)
    parser.add_argument("--build", type=Path, default=None, help="the build tree (default: SOURCE/build/release)")
    parser.add_argument("files", nargs="*", type=Path, help="Markdown files (default: SOURCE/README.md)")
    arguments = parser.parse_args()
    source = arguments.source.resolve()
    build = (arguments.build or source / "build/release").resolve()
    checker = Checker(source, build)
    for markdown in arguments.files or [source / "README.md"]:
        for command in code_lines(markdown.read_text()):
            checker.check(command)
    if checker.problems:
        print(f"check-readme-commands: {len(checker.problems)} problem(s):")
        for problem in checker.problems:
            print("  " + problem)
        return 1
    print(f"check-readme-commands: {checker.checked} commands checked, all paths, presets and options exist")
    return 0


if __name__ == "__main__":
    sys.exit(main())
