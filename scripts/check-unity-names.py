#!/usr/bin/env python3
"""Names a unity build would see twice: scripts/test.sh runs this before building.

A unity build (CMakeLists.txt, SIGHTLINE_UNITY) compiles a target's files in batches, so two
files of one target that define the same name in an anonymous namespace (or as `static`) clash
as soon as a batch holds both, and which files share a batch moves as files are added. This
check does not depend on the batches: it lists every name that two files of one target define
at the top level of an anonymous namespace. Identical `using` aliases are allowed (redeclaring
them is legal). It reads the code line by line (definitions start in column 0, as
.clang-format lays them out), so it is a lint, not a parser.
Usage: scripts/check-unity-names.py   (exit 1 and a list when a name is defined twice)
"""
import collections
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
# One entry per unity target: the files it compiles.
TARGETS = {
    "sightline_core": ["core/**/*.cpp"],
    "sightline_io": ["io/*.cpp"],
    "sightline_render": ["render/*.cpp"],
    "sightline_app": ["app/*.cpp"],
    "sightline_tool_objects": ["tools/*.cpp"],
    "sightline_unit_tests": ["tests/unit/*.cpp", "tests/*.cpp"],
    "sightline_cli_tests": ["tests/cli/*.cpp"],
    "sightline_regress_tests": ["tests/regress/*.cpp"],
    "sightline_python": ["python/src/*.cpp"],
}
OPEN = re.compile(r"^namespace\s*\{")
CLOSE = re.compile(r"^\}\s*//\s*namespace\s*$")
ALIAS = re.compile(r"^using\s+(\w+)\s*=")
TYPE = re.compile(r"^(?:struct|class|union|enum(?:\s+class)?)\s+(\w+)")
VARIABLE = re.compile(r"^(?:static\s+)?(?:inline\s+)?(?:constexpr|const)\s+[\w:<>,\s\*]+?\b(\w+)\s*(?:=|\{|\[)")
FUNCTION = re.compile(
    r"^(?:static\s+|constexpr\s+|inline\s+|const\s+|\[\[\w+\]\]\s+)*"
    r"(?:[\w:]+(?:<[^;{]*?>)?[\s\*&]+)+(\w+)\s*\(")
NOT_NAMES = {"operator", "if", "for", "while", "switch", "return", "TEST_CASE", "SECTION"}


def definitions(path):
    """(name, text) of each definition at the top of an anonymous namespace, or static."""
    inside = False
    for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
        if OPEN.match(line):
            inside = True
            continue
        if inside and CLOSE.match(line):
            inside = False
            continue
        if not (inside or line.startswith("static ")) or not line[:1].isalpha():
            continue
        m = ALIAS.match(line)
        if m:
            yield m.group(1), line.strip()
            continue
        for rx in (TYPE, VARIABLE, FUNCTION):
            m = rx.match(line)
            if m and m.group(1) not in NOT_NAMES:
                yield m.group(1), None
                break


def main():
    clashes = []
    for target, patterns in TARGETS.items():
        seen = collections.defaultdict(list)  # name -> [(file, alias text)]
        for pattern in patterns:
            for path in sorted(ROOT.glob(pattern)):
                for name, text in set(definitions(path)):
                    seen[name].append((path.relative_to(ROOT).as_posix(), text))
        for name, where in sorted(seen.items()):
            files = sorted({f for f, _ in where})
            aliases = {t for _, t in where}
            if len(files) > 1 and not (len(aliases) == 1 and None not in aliases):
                clashes.append(f"{target}: `{name}` in {', '.join(files)}")
    for c in clashes:
        print(f"check-unity-names: {c}", file=sys.stderr)
    if clashes:
        print("check-unity-names: give each a distinct name or share one definition in a header",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
