"""Issue 27: the report `python3 -m inshape.reproduce` writes goes through inshape._files.write_file,
the command's write contract (cli/output.hpp) in Python."""
import os
import stat

import pytest

from inshape._files import write_file


def test_regular_file_replaced_with_its_mode(tmp_path):
    target = tmp_path / "index.html"
    target.write_text("old")
    os.chmod(target, 0o600)
    write_file(str(target), "new")
    assert target.read_text() == "new"
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o600
    assert [p.name for p in tmp_path.iterdir()] == ["index.html"]  # no temporary left


def test_planted_symlink_and_link_targets(tmp_path):
    victim = tmp_path / "victim"
    victim.write_text("precious")
    (tmp_path / "fig.png.tmp-inshape").symlink_to(victim)  # a guessable name: never used
    write_file(str(tmp_path / "fig.png"), b"\x89PNG")
    assert victim.read_text() == "precious"
    real = tmp_path / "real.png"
    real.write_text("old")
    (tmp_path / "link.png").symlink_to("real.png")
    write_file(str(tmp_path / "link.png"), b"png")
    assert (tmp_path / "link.png").is_symlink() and real.read_bytes() == b"png"


def test_special_files_in_place_and_errors(tmp_path):
    write_file("/dev/null", b"x")
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    with pytest.raises(OSError, match="No space left"):
        write_file("/dev/full", b"x" * 100000)
    if os.geteuid() != 0:
        ro = tmp_path / "ro"
        ro.write_text("keep")
        os.chmod(ro, 0o444)
        with pytest.raises(PermissionError, match="Permission denied"):
            write_file(str(ro), "new")
        assert ro.read_text() == "keep"
