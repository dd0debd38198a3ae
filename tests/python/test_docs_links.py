"""Docs and comments are true about files: every relative link of the Markdown docs points at a file
that exists (and at a heading that exists, for #anchors into Markdown), every repository path cited
in the sources and docs exists, and nothing cites a path outside the repository (a reader of the code
cannot open /work/..., ../shared/... or a reference file that is not in the tree).

Checks the tree as it is at test time, so files may move: what is cited must move with them."""
import os
import re
import subprocess

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
# Where comments and docs cite files (the brief of issue 26: src/, include/, cli/, python/, web/,
# tests/, scripts/), plus the examples, benchmarks, fuzzers and CMake helpers.
SOURCE_DIRS = ("src", "include", "cli", "python", "web", "tests", "scripts", "examples", "bench", "fuzz", "cmake")
SOURCE_EXT = (".cpp", ".hpp", ".h", ".c", ".py", ".pyi", ".js", ".mjs", ".ts", ".html", ".css", ".cmake", ".txt",
              ".sh", ".inc", ".in", ".md")
TOP = ("docs", "src", "include", "cli", "python", "web", "tests", "scripts", "examples", "bench", "fuzz", "cmake",
       ".ci")
# A path into the repository: a top-level folder, then folders and a file name with an extension (a
# folder alone or a pattern like tests/golden/{name}.st is not a file citation). Not preceded by a
# path character, so `families/ei_type.hpp` relative to src/ and URLs' paths are left alone.
CITED = re.compile(r"(?<![\w./@$-])((?:%s)/[\w.+-]+(?:/[\w.+-]+)*\.[A-Za-z][\w]*)" % "|".join(re.escape(t) for t in TOP))
# Paths outside the repository: the machine's work tree, a sibling checkout, a reference file that
# lives outside it.
OUTSIDE = re.compile(r"/work/|\.\./shared\b|shared/reference|(?<![\w/.-])shapers\.md\b")
MD_LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
MD_REF = re.compile(r"^\s*\[[^\]]+\]:\s*(\S+)", re.M)


def tracked_files():
    """The files of the tree: git's list when this is a checkout, else a walk that skips build trees."""
    try:
        out = subprocess.run(["git", "-C", ROOT, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                             capture_output=True, check=True).stdout
        files = [f for f in out.decode().split("\0") if f and os.path.isfile(os.path.join(ROOT, f))]
        if files:
            return files
    except (OSError, subprocess.CalledProcessError):
        pass
    files = []
    for dirpath, dirnames, filenames in os.walk(ROOT):
        dirnames[:] = [d for d in dirnames if not d.startswith((".git", "build", "node_modules"))
                       and not os.path.exists(os.path.join(dirpath, d, "CMakeCache.txt"))]
        files += [os.path.relpath(os.path.join(dirpath, f), ROOT) for f in filenames]
    return files


FILES = tracked_files()
MARKDOWN = sorted(f for f in FILES if f.endswith(".md") and (f == "README.md" or f.startswith(("docs/", "examples/"))))
SOURCES = sorted(f for f in FILES if f.endswith(SOURCE_EXT) and f.split("/")[0] in SOURCE_DIRS)
THIS = os.path.relpath(os.path.abspath(__file__), ROOT)


def read(rel):
    with open(os.path.join(ROOT, rel), encoding="utf-8", errors="replace") as f:
        return f.read()


def slug(heading):
    """GitHub's anchor of a Markdown heading: lower case, punctuation dropped, spaces to '-'."""
    text = re.sub(r"`|\*\*?|_(?=\w)|(?<=\w)_", "", heading.strip().lower())
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors(rel):
    found, fenced = set(), False
    for line in read(rel).splitlines():
        if line.lstrip().startswith("```"):
            fenced = not fenced
        elif not fenced and re.match(r"#{1,6}\s", line):
            base = slug(line.lstrip("#"))
            name, n = base, 1
            while name in found:  # repeated headings get -1, -2, ...
                name, n = f"{base}-{n}", n + 1
            found.add(name)
    found |= set(re.findall(r"<a\s+(?:name|id)=\"([^\"]+)\"", read(rel)))
    return found


def without_code_blocks(text):
    return re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)


def test_the_lists_are_not_empty():
    # A broken file list would make every other test pass vacuously.
    assert "README.md" in MARKDOWN and "docs/theory.md" in MARKDOWN
    assert "src/filter.cpp" in SOURCES or any(f.endswith("/filter.cpp") for f in SOURCES)
    assert len(SOURCES) > 100


@pytest.mark.parametrize("doc", MARKDOWN)
def test_relative_links_exist(doc):
    text = without_code_blocks(read(doc))
    bad = []
    for target in MD_LINK.findall(text) + MD_REF.findall(text):
        if re.match(r"[a-z][a-z0-9+.-]*:", target, re.I):  # http:, https:, mailto:
            continue
        path, _, fragment = target.partition("#")
        resolved = os.path.normpath(os.path.join(os.path.dirname(doc), path)) if path else doc
        if resolved.startswith(".."):
            bad.append(f"{target}: outside the repository")
        elif not os.path.exists(os.path.join(ROOT, resolved)):
            bad.append(f"{target}: no such file")
        elif fragment and resolved.endswith(".md") and fragment not in anchors(resolved):
            bad.append(f"{target}: no heading #{fragment} in {resolved}")
    assert not bad, f"{doc}: broken links:\n  " + "\n  ".join(bad)


def exists(path, cited_in):
    """A cited path exists from the repository's root, or from the citing file's folder (CMake's
    and the Python package's own relative paths: python/CMakeLists.txt names src/bindings.cpp)."""
    return any(os.path.exists(os.path.join(ROOT, base, path)) for base in ("", os.path.dirname(cited_in)))


def citations(text):
    """The repository paths `text` cites, without placeholders (tests/test_NAME.cpp) and without
    another project's paths (Klipper's scripts/calibrate_shaper.py)."""
    for match in CITED.finditer(text):
        path = match.group(1)
        if "NAME" in path or re.search(r"Klipper'?s?\s+$", text[max(0, match.start() - 12):match.start()]):
            continue
        yield path


# A public header named as it is included: inshape/filter.hpp is include/inshape/filter.hpp (or a
# header the build generates from cmake/NAME.hpp.in).
HEADER = re.compile(r"(?<![\w./-])(inshape/[\w]+\.hpp)\b")


def header_exists(path):
    name = path.split("/", 1)[1]
    return os.path.exists(os.path.join(ROOT, "include", path)) or os.path.exists(os.path.join(ROOT, "cmake", name + ".in"))


@pytest.mark.parametrize("rel", [f for f in SOURCES + MARKDOWN if f != THIS])
def test_cited_repository_files_exist(rel):
    text = read(rel)
    missing = sorted({p for p in citations(text) if not exists(p, rel)} |
                     {p for p in HEADER.findall(text) if not header_exists(p)})
    assert not missing, f"{rel} cites files that do not exist: {missing}"


def test_nothing_cites_a_path_outside_the_repository():
    bad = []
    for rel in FILES:
        if rel == THIS or not rel.endswith(SOURCE_EXT + (".md", ".json", ".toml", ".cfg", ".yml", ".yaml")) \
                and os.path.basename(rel) not in ("Makefile", "install-deps", "run", "CMakeLists.txt"):
            continue
        for n, line in enumerate(read(rel).splitlines(), 1):
            if OUTSIDE.search(line):
                bad.append(f"{rel}:{n}: {line.strip()[:100]}")
    assert not bad, "paths outside the repository:\n  " + "\n  ".join(bad)


def test_the_checks_catch_what_they_are_for():
    # The patterns themselves: a citation of a moved file is caught, a relative one is not taken for
    # a repository path, and the outside paths are recognised.
    assert CITED.findall("see src/design/designer.cpp and docs/theory.md.") == ["src/design/designer.cpp",
                                                                                "docs/theory.md"]
    assert CITED.findall("families/ei_type.hpp, tests/golden/{name}.st, https://x.org/docs/a.md") == []
    assert list(citations("Klipper's scripts/calibrate_shaper.py, tests/test_NAME.cpp, src/x.cpp")) == ["src/x.cpp"]
    assert not exists("src/no_such_file.cpp", "src/families/positive.cpp")
    assert exists("src/bindings.cpp", "python/CMakeLists.txt")
    assert HEADER.findall("#include <inshape/filter.hpp> (include/inshape/mode.hpp)") == ["inshape/filter.hpp"]
    assert header_exists("inshape/version.hpp") and not header_exists("inshape/no_such_header.hpp")
    assert OUTSIDE.search("(shapers.md)") and OUTSIDE.search("/work/shared/seed") and OUTSIDE.search("../shared/x")
    assert not OUTSIDE.search("my_shapers.md") and not OUTSIDE.search("docs/shapers.md")
    assert slug("Overtravel (seed eq 1-4)") == "overtravel-seed-eq-1-4"
    assert slug("The `--format c` export") == "the---format-c-export"
