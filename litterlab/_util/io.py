"""Atomic file writes: a temporary file in the same folder, then ``os.replace``.

An interrupted write leaves the previous file intact, never a half-written one.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path


def ensure_folder(path: str | Path) -> Path:
    """Make ``path``'s folder and those above it; a file where one should be, or a folder that
    cannot be made, is one ``ValueError`` naming ``path``."""
    path = Path(path)
    above = next((p for p in path.parents if p.exists()), None)
    if above is not None and not above.is_dir():
        raise ValueError(f"cannot write {path}: {above} is a file, not a folder")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ValueError(f"cannot write {path}: {e.strerror or e}") from None
    return path


def atomic_write(path: Path, write: Callable[[Path], object]) -> Path:
    """Call ``write(tmp_path)`` and move the result onto ``path`` atomically; a folder that cannot
    be made or written to is one ``ValueError`` naming ``path`` (:func:`ensure_folder`)."""
    path = ensure_folder(path)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=path.suffix, dir=path.parent)
    except OSError as e:  # a folder the user named that cannot be written to
        raise ValueError(f"cannot write {path}: {e.strerror or e}") from None
    os.close(fd)
    try:
        write(Path(tmp))
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the file ordinary permissions
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def atomic_write_text(path: Path, text: str) -> Path:
    return atomic_write(path, lambda p: p.write_text(text))


def atomic_savez(path: Path, **arrays) -> Path:
    """``np.savez_compressed`` to ``path``, atomically."""
    import numpy as np

    def write(tmp: Path):
        with open(tmp, "wb") as fh:
            np.savez_compressed(fh, **arrays)

    return atomic_write(Path(path), write)


def read_npz(path, what: str, hint: str = "") -> dict:
    """All arrays of an ``.npz`` file, or one ``ValueError`` naming ``what`` is missing or unreadable."""
    import numpy as np

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{what} not found: {path}" + (f" ({hint})" if hint else ""))
    try:
        with np.load(path, allow_pickle=False) as z:
            return {k: z[k] for k in z.files}
    except (ValueError, OSError, EOFError) as e:
        raise ValueError(f"{path} is not a valid {what} (unreadable: {e})") from None
