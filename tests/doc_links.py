#!/usr/bin/env python3
"""Checks that every relative link in README.md and docs/*.md names an existing file, and an
existing heading where it has an anchor, so the docs cannot point into nothing after a move."""
import pathlib
import re
import sys

LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
FENCE = re.compile(r"^(```|~~~)")


def prose(text):
    """The lines outside fenced code blocks: a [x](y) in code is not a link, nor a # a heading."""
    inside = False
    for number, line in enumerate(text.splitlines(), 1):
        if FENCE.match(line.lstrip()):
            inside = not inside
        elif not inside:
            yield number, line


def slug(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces as hyphens."""
    text = re.sub(r"[`*_]", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(file):
    seen = {}
    result = set()
    for _, line in prose(file.read_text(encoding="utf-8")):
        match = re.match(r"#{1,6}\s+(.*)", line)
        if match:
            base = slug(match.group(1))
            count = seen.get(base, 0)
            seen[base] = count + 1
            result.add(base if count == 0 else f"{base}-{count}")
    return result


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent.parent)
    files = [root / "README.md"] + sorted((root / "docs").glob("*.md"))
    broken = []
    for file in files:
        for number, line in prose(file.read_text(encoding="utf-8")):
            for target in LINK.findall(re.sub(r"`[^`]*`", "", line)):
                if re.match(r"[a-z]+:", target):  # https:, mailto: are not this tree's to check
                    continue
                path, _, anchor = target.partition("#")
                linked = (file.parent / path).resolve() if path else file
                where = f"{file.relative_to(root)}:{number}: {target}"
                if not linked.exists():
                    broken.append(f"{where}: no such file")
                elif anchor and linked.suffix == ".md" and anchor not in anchors(linked):
                    broken.append(f"{where}: no heading #{anchor} in {linked.relative_to(root)}")
    for line in broken:
        print(line)
    if not broken:
        print(f"doc links: every relative link in {len(files)} files resolves")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
