"""Every code block of docs/deploy.md works as printed: the C programs compile (strict C99) and run,
the `inshape export` commands run. A C block that starts with an `inshape export ...` comment is
built against the files that command writes (in a temporary directory standing for `gen`)."""

import os
import re
import shlex
import shutil
import subprocess
from pathlib import Path

import pytest

import inshape_ctypes as ic

ROOT = Path(__file__).resolve().parents[2]
DOC = (ROOT / "docs" / "deploy.md").read_text()
BLOCKS = re.findall(r"^```(\w*)\n(.*?)^```$", DOC, re.S | re.M)
CC = shutil.which("cc") or shutil.which("gcc")
LIB = ic.library_path()
CLI = os.environ.get("INSHAPE_CLI") or (str(Path(LIB).resolve().parent.parent / "bin" / "inshape") if LIB else None)
pytestmark = pytest.mark.skipif(not (CC and LIB and CLI and Path(CLI).exists()),
                                reason="needs cc, libinshape.so and the inshape CLI")
C_BLOCKS = [b for lang, b in BLOCKS if lang == "c"]
EXPORTS = [b for lang, b in BLOCKS if lang in ("", "sh") and b.startswith("inshape export --format")
           and "|" not in b.split("\n")[0]]  # the synopsis (c|st|json) is not a command


def test_the_doc_has_the_blocks_this_test_runs():
    assert len(C_BLOCKS) == 3 and len(EXPORTS) == 2


def run_export(command, out_dir):
    args = shlex.split(command.replace("\\\n", " "))
    assert args[:2] == ["inshape", "export"]
    args[args.index("--output") + 1] = str(out_dir)
    r = subprocess.run([CLI] + args[1:], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


@pytest.mark.parametrize("command", EXPORTS)
def test_export_commands_run_as_printed(tmp_path, command):
    run_export(command, tmp_path / "gen")
    assert any((tmp_path / "gen").iterdir())


@pytest.mark.parametrize("index", range(len(C_BLOCKS)))
def test_c_blocks_compile_and_run_as_printed(tmp_path, index):
    code = C_BLOCKS[index]
    main = tmp_path / "main.c"
    main.write_text(code)
    flags = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2"]
    m = re.match(r"/\* (inshape export .*?)\n \* cc ", code, re.S)
    if m:  # an exported filter: generate it, build the program with it
        command = re.sub(r"\\?\n \*\s*", " ", m.group(1))
        gen = tmp_path / "gen"
        run_export(command, gen)
        name = shlex.split(command)[shlex.split(command).index("--name") + 1]
        cmd = [CC] + flags + [f"-I{gen}", str(main), str(gen / f"{name}.c"), "-lm", "-o", str(tmp_path / "prog")]
    else:  # the C API
        libdir = str(Path(LIB).resolve().parent)
        cmd = [CC] + flags + [f"-I{ROOT / 'include'}", str(main), f"-L{libdir}", f"-Wl,-rpath,{libdir}",
                              "-linshape", "-linshape_core", "-o", str(tmp_path / "prog")]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    p = subprocess.run([str(tmp_path / "prog")], capture_output=True, text=True, timeout=30)
    assert p.returncode == 0, p.stderr
    assert p.stderr == ""  # no error message, no unexpected status bits
    assert "rest at" in p.stdout or "v " in p.stdout
    if "rest at" in p.stdout:  # the load comes to rest where predicted
        nums = [float(v) for v in re.findall(r"-?\d+\.\d+", p.stdout.splitlines()[-1])]
        assert nums[0] > 1.0
        if len(nums) == 2:
            assert abs(nums[0] - nums[1]) < 1e-9
