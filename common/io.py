"""Files between stages: atomic writes, checked loads, seeding.

Every array file that passes between stages is an `.npz` checked against a schema from
`common/schema.py` on load; anything wrong raises `DataError` with the file name and the problem.
Writes go to a temporary file in the same folder and are renamed into place, so a crash or a bad
input never leaves a half-written or overwritten output behind.
"""
import hashlib
import os
import random
import tempfile
import zipfile

import numpy as np


class DataError(Exception):
    """Bad input: the message names the file and what is wrong."""


def seed_everything(seed):
    random.seed(seed)
    np.random.seed(seed % 2**32)
    try:
        import torch
        torch.manual_seed(seed)
        torch.use_deterministic_algorithms(True, warn_only=True)
    except ImportError:
        pass


def file_digest(path):
    """The first 16 hex digits of a file's sha256: which checkpoint produced or judged an output."""
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()[:16]


def _atomic(path, write):
    path = str(path)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix="." + os.path.basename(path) + ".", suffix=".tmp")
    os.close(fd)
    try:
        write(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def atomic_write_text(path, text):
    def write(tmp):
        with open(tmp, "w") as f:
            f.write(text)
    _atomic(path, write)


def atomic_save_npz(path, **arrays):
    """np.savez_compressed, atomically. `path` should end in .npz."""
    def write(tmp):
        with open(tmp, "wb") as f:
            np.savez_compressed(f, **arrays)
    _atomic(path, write)


def atomic_torch_save(obj, path):
    import torch
    _atomic(path, lambda tmp: torch.save(obj, tmp))


def load_torch(path):
    import torch
    if not os.path.isfile(path):
        raise DataError(f"{path}: checkpoint not found")
    try:
        return torch.load(path, map_location="cpu", weights_only=False)
    except Exception as e:  # truncated zip, wrong file type, ...
        raise DataError(f"{path}: not a readable checkpoint ({type(e).__name__}: {e})") from None


def read_npz(path):
    """Load every array of an npz into a dict, turning unreadable files into one DataError."""
    path = str(path)
    if not os.path.isfile(path):
        raise DataError(f"{path}: file not found")
    try:
        with np.load(path, allow_pickle=False) as z:
            return {k: z[k] for k in z.files}
    except (zipfile.BadZipFile, EOFError, OSError, ValueError, KeyError) as e:
        raise DataError(f"{path}: not a readable .npz file, truncated or corrupt ({e})") from None
