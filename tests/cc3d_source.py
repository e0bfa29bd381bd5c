"""CompuCell3D's own source (its demo projects, PySteppables.py) for the tests that compare with it.

Where it is comes only from the environment variable ``CPM_CC3D_SOURCE`` (README: "Testing against
CompuCell3D's demos"): a git repository of CompuCell3D (a clone, or a bare mirror) or a plain
folder holding its files.  Unset or unreadable, the tests that need it are skipped with the reason.
"""
from __future__ import annotations

import io
import os
import shutil
import subprocess
import tarfile
from pathlib import Path

import pytest

ENV = "CPM_CC3D_SOURCE"


def root() -> Path:
    """The source root, or skip the calling test saying how to provide it."""
    v = os.environ.get(ENV)
    if not v:
        pytest.skip(f"{ENV} is not set (point it at a clone of CompuCell3D's repository to run this test)")
    p = Path(v)
    if not p.exists():
        pytest.skip(f"{ENV}={v} does not exist")
    return p


def _is_git(p: Path) -> bool:
    return subprocess.run(["git", "-C", str(p), "rev-parse", "--git-dir"], capture_output=True).returncode == 0


def extract(paths: list[str], dest: Path) -> Path:
    """Copy the given repository paths (folders or files) under ``dest``; returns ``dest``."""
    src = root()
    if (src / paths[0]).exists():                       # a work tree or a plain folder of the files
        for rel in paths:
            s, d = src / rel, dest / rel
            d.parent.mkdir(parents=True, exist_ok=True)
            (shutil.copytree if s.is_dir() else shutil.copy2)(s, d)
        return dest
    if not _is_git(src):
        pytest.skip(f"{ENV}={src} holds neither {paths[0]} nor a git repository")
    try:
        data = subprocess.run(["git", "-C", str(src), "archive", "HEAD", *paths], check=True,
                              capture_output=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        pytest.skip(f"cannot read {paths} from {src}: {e}")
    with tarfile.open(fileobj=io.BytesIO(data)) as tar:
        tar.extractall(dest, filter="data")
    return dest


def read_text(rel: str) -> str:
    """One file of the source, as text (skips when it cannot be read)."""
    src = root()
    if (src / rel).is_file():
        return (src / rel).read_text()
    try:
        return subprocess.run(["git", "-C", str(src), "show", f"HEAD:{rel}"], capture_output=True, text=True,
                              check=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        pytest.skip(f"cannot read {rel} from {src}: {e}")
