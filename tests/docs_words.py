#!/usr/bin/python3
"""The repository speaks of the product, not of how it was made.

Every tracked text file is searched for words that belong to the process that produced it
(sessions, trackers, issue numbers) rather than to the tool; the prose pages (README.md,
ARCHITECTURE.md, docs/**/*.md) are also searched for first-person authorship ("I" as a word).
A figure names its machine (CPU model, instruction set) and commit instead. Relative links of
the Markdown pages must reach an existing file and, with a #fragment, an existing heading.

Usage: docs_words.py [--root DIR]. Outside a git checkout (a source tarball) it passes with a
message: the file list comes from `git ls-files`.
"""
import argparse
import re
import subprocess
import sys
from pathlib import Path

PROCESS_WORDS = re.compile(r"session|tracker|issue [0-9]|the issue", re.IGNORECASE)

# (path, the matching text) pairs that are code identifiers, not prose, each with its reason;
# a path alone ("*" as the text) allows the whole file.
ALLOWED = {
    # subprocess.Popen's keyword: the child gets its own process group, so that kill -9 reaches
    # every process of the sweep at once.
    ("tests/cli/test_sweep.py", "start_new_session=True"),
    # This test's own pattern and allow-list.
    ("tests/docs_words.py", "*"),
}

# First person: the pages where prose speaks to the reader.
PROSE = re.compile(r"^(README\.md|ARCHITECTURE\.md|docs/.*\.md)$")
FIRST_PERSON = re.compile(r"(?<![\w`'/.-])I(?![\w`'/.-])")


def tracked_files(root):
    try:
        out = subprocess.run(["git", "ls-files", "-z"], cwd=root, capture_output=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    return [name for name in out.stdout.decode().split("\0") if name]


def text_of(path):
    try:
        data = path.read_bytes()
    except OSError:
        return None
    if b"\0" in data[:8192]:
        return None  # binary: figures, stores
    return data.decode("utf-8", errors="replace")


def allowed(name, line):
    return (name, "*") in ALLOWED or any(name == path and text in line
                                         for path, text in ALLOWED)


def prose_lines(text):
    """The lines of a Markdown page outside code blocks, with inline code removed: what a reader
    reads as sentences (a variable I in a formula is in code)."""
    inside = False
    for number, line in enumerate(text.splitlines(), 1):
        if line.lstrip().startswith("```"):
            inside = not inside
            continue
        if not inside:
            yield number, re.sub(r"`[^`]*`", "", line)


def anchors(text):
    """GitHub's heading anchors: lower case, punctuation dropped, spaces to hyphens."""
    found = set()
    for line in text.splitlines():
        m = re.match(r"#{1,6} (.*)", line)
        if m:
            slug = re.sub(r"[^\w\- ]", "", m.group(1).strip().lower()).replace(" ", "-")
            found.add(slug)
    return found


def check_links(root, name, text, problems):
    page = root / name
    for number, line in prose_lines(text):
        for target in re.findall(r"\]\(([^)\s]+)\)", line):
            if re.match(r"[a-z]+:", target):
                continue  # http:, mailto:
            path, _, fragment = target.partition("#")
            dest = (page.parent / path).resolve() if path else page
            if not dest.exists():
                problems.append(f"{name}:{number}: link to {target}: no such file")
            elif fragment and dest.suffix == ".md":
                if fragment not in anchors(dest.read_text()):
                    problems.append(f"{name}:{number}: link to {target}: no such heading")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--root", default=Path(__file__).resolve().parent.parent, type=Path)
    root = parser.parse_args().root
    names = tracked_files(root)
    if names is None:
        print(f"docs_words: {root} is not a git checkout; nothing to check")
        return 0
    problems = []
    for name in names:
        text = text_of(root / name)
        if text is None:
            continue
        for number, line in enumerate(text.splitlines(), 1):
            if PROCESS_WORDS.search(line) and not allowed(name, line):
                problems.append(f"{name}:{number}: {line.strip()}")
        if PROSE.match(name):
            for number, line in prose_lines(text):
                if FIRST_PERSON.search(line) and not allowed(name, line):
                    problems.append(f"{name}:{number}: first person: {line.strip()}")
            check_links(root, name, text, problems)
    for problem in problems:
        print(problem)
    print(f"docs_words: {len(names)} tracked files, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
