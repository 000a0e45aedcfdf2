"""tool_output.py - the one atomic-output writer of the repository's Python scripts (the Python twin of
tool_output.c, which holds the only rename() of the C tools).

Used by spec/worked_examples.py and conformance/adapters/independent.py, which are independent
re-implementations of the specification: this module therefore imports nothing but the standard
library, never polvis, libpolvis or numpy, and computes nothing; it only puts finished bytes under
their final name. (The installed `polvis` package cannot import it and has its own writer,
bindings/python/polvis/png.py write_file.)

    write_atomic(path, data)      bytes (or str, written as UTF-8) to a temporary file in the same
                                  folder, fsynced unless sync=False, then renamed over path; on any
                                  failure the temporary file is removed and path is left as it was.
    with atomic_dir(final) as d:  fill the new folder d; on leaving the block it is renamed to final
                                  (all or nothing). If final already exists (another process won the
                                  race) or anything fails, d is removed and OSError is raised.

Scripts outside tools/common/ import it with
    sys.path.insert(0, os.path.join(REPO, "tools", "common")); import tool_output
"""

import contextlib
import os
import shutil
import tempfile


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomic(path, data, sync=True):
    """Writes data under path through a temporary file in the same folder and one rename.
    The file gets the mode a plain open() would give it (0666 minus the umask)."""
    if isinstance(data, str):
        data = data.encode("utf-8")
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            if sync:
                f.flush()
                os.fsync(f.fileno())
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


@contextlib.contextmanager
def atomic_dir(final):
    """A new temporary folder beside final, renamed to final when the block ends without an error."""
    parent = os.path.dirname(os.path.abspath(final))
    tmp = tempfile.mkdtemp(prefix=".tmp-", dir=parent)
    try:
        yield tmp
        if os.path.lexists(final):  # os.replace would replace an empty folder; keep the first one
            raise FileExistsError(17, "already exists", final)
        os.replace(tmp, final)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
