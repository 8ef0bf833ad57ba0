"""Output files written whole or not at all: checked before the work, staged, renamed into place.

A command that computes for minutes and then writes (``biped9 walk --out``, ``reproduce``)
checks its output directory first (`check_output_dir`: a file in the way, a directory that
cannot be written), so bad input fails before the work. It then writes every file of the set
to a temp file beside its final name and renames them all into place only once all of them
are complete (`write_files`); one file alone goes the same way (`write_atomic`). A full disk
or any other write error leaves the directory as it was (no half-written file, no empty
directory we made) and is one `OutputError` naming the file and the reason.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from biped9.errors import OutputError

#: Temp files start with this (a sweep removes its stale ones by it).
TMP_PREFIX = ".tmp-"

#: Writes a file at the path it is given.
Writer = Callable[[Path], object]


def png_writer(make_figure: Callable[[], Any], dpi: int = 110) -> Writer:
    """A writer that draws ``make_figure()`` (a matplotlib figure), saves it as PNG, closes it.

    The figure is made only when the file is written, so a set of figures is not all in memory.
    """

    def write(path: Path) -> None:
        import matplotlib.pyplot as plt

        figure = make_figure()
        try:
            figure.savefig(path, dpi=dpi, format="png")
        finally:
            plt.close(figure)

    return write


def _reason(error: OSError) -> str:
    return error.strerror or str(error)


def _existing_ancestor(path: Path) -> Path:
    """``path`` or its nearest ancestor that exists (anything, not only a directory)."""
    path = path.absolute()
    while not path.exists() and path != path.parent:
        path = path.parent
    return path


def check_output_dir(out_dir: str | Path) -> None:
    """Check that ``out_dir`` is, or can be made, a directory we can write into; make nothing.

    Raises:
        OutputError: if ``out_dir`` or one of its parents is a file, or the directory it would
            be written in refuses a file (read-only, no permission, ...).
    """
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise OutputError(f"cannot write into {out_dir}: it is a file, not a directory")
    existing = _existing_ancestor(out_dir)
    if not existing.is_dir():
        raise OutputError(f"cannot create {out_dir}: {existing} is a file, not a directory")
    try:
        handle, probe = tempfile.mkstemp(prefix=f"{TMP_PREFIX}probe-", dir=existing)
    except OSError as error:
        raise OutputError(f"cannot write into {existing}: {_reason(error)}") from None
    os.close(handle)
    os.unlink(probe)


def _temp_path(path: Path) -> Path:
    # the final name's suffix stays last: numpy and matplotlib pick the format by it
    return path.with_name(f"{TMP_PREFIX}{os.getpid()}-{path.name}")


def _sync(path: Path) -> None:
    """Flush ``path`` to the disk, so a rename never publishes a file the disk does not hold."""
    handle = os.open(path, os.O_RDONLY)
    try:
        os.fsync(handle)
    finally:
        os.close(handle)


def write_atomic(path: str | Path, write: Writer) -> Path:
    """``write(temp_path)``, then rename the temp file onto ``path`` (same directory).

    Raises:
        OutputError: if the write or the rename fails (the temp file is removed).
    """
    path = Path(path)
    return _write_all(path.parent, {path.name: write})[0]


def write_files(out_dir: str | Path, writers: Mapping[str, Writer]) -> list[Path]:
    """Write a set of files into ``out_dir`` (created if missing), all of them or none.

    Args:
        out_dir: the directory.
        writers: file name (no directory part) -> a function writing that file at the path it
            is given (a temp file beside the final one).

    Returns:
        the paths written, in the order of ``writers``.

    Raises:
        OutputError: if a file cannot be written (a full disk, ...) or is in the way (a
            directory of that name); ``out_dir`` is then as it was before the call.
    """
    out_dir = Path(out_dir)
    for name in writers:
        if Path(name).name != name:
            raise OutputError(f"an output name must be a file name, got {name!r}")
        if (out_dir / name).is_dir():
            raise OutputError(
                f"cannot write {out_dir / name}: a directory of that name is in the way"
            )
    check_output_dir(out_dir)
    return _write_all(out_dir, writers)


def _write_all(out_dir: Path, writers: Mapping[str, Writer]) -> list[Path]:
    """`write_files` without the checks: stage every file, then rename them all into place."""
    finals = [out_dir / name for name in writers]
    made = [p for p in (out_dir, *out_dir.parents) if not p.exists()][::-1]
    staged: list[Path] = []
    current = out_dir
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        for final, write in zip(finals, writers.values(), strict=True):
            current = final
            staged.append(_temp_path(final))
            write(staged[-1])
            _sync(staged[-1])
        for temp, final in zip(staged, finals, strict=True):
            current = final
            os.replace(temp, final)
    except BaseException as error:
        for temp in staged:
            with contextlib.suppress(OSError):
                temp.unlink(missing_ok=True)
        for folder in reversed(made):
            with contextlib.suppress(OSError):
                folder.rmdir()  # only if still empty
        if isinstance(error, OSError):
            raise OutputError(f"cannot write {current}: {_reason(error)}") from None
        raise
    return finals
