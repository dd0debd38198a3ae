"""Writing a file the way the `inshape` command does (cli/output.hpp), for the report
`python3 -m inshape.reproduce` writes: a regular file (or a new name) goes to an unpredictable
temporary beside it (tempfile.mkstemp: O_EXCL, so nothing planted in a shared directory is followed),
is synced and renamed over the target with the target's mode kept (a symlink is followed: the file it
points to is replaced, the link stays); anything else (/dev/null, a FIFO, a device) is written in
place; a target we may not write (0444 for anyone but root) raises PermissionError as `>` does."""
from __future__ import annotations

import os
import stat
import tempfile


def write_file(path: str, data: bytes | str) -> None:
    if isinstance(data, str):
        data = data.encode("utf-8")
    real = os.path.realpath(path)
    try:
        st = os.stat(real)
    except FileNotFoundError:
        st = None
    if st is not None and not stat.S_ISREG(st.st_mode):
        if stat.S_ISDIR(st.st_mode):
            raise IsADirectoryError(f"cannot write '{path}': is a directory")
        with open(real, "wb", buffering=0) as f:  # in place: never replace a device or a FIFO
            f.write(data)
        return
    if st is not None and not os.access(real, os.W_OK, effective_ids=os.access in os.supports_effective_ids):
        raise PermissionError(f"cannot write '{path}': Permission denied")
    directory, name = os.path.split(real)
    fd, temp = tempfile.mkstemp(prefix="." + name + ".inshape-", dir=directory or ".")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
            if st is not None:
                os.fchmod(f.fileno(), stat.S_IMODE(st.st_mode))
            else:
                mask = os.umask(0)
                os.umask(mask)
                os.fchmod(f.fileno(), 0o666 & ~mask)  # what open() would have made; mkstemp makes 0600
        os.replace(temp, real)
    except BaseException:
        try:
            os.unlink(temp)
        except FileNotFoundError:
            pass
        raise
