"""Shared fixtures. Importing sitrobot here, before any test module imports dm_control, chooses
MUJOCO_GL=egl first."""

import os
import shutil
import subprocess

import pytest

import sitrobot  # noqa: F401


class Tmpfs:
    """Small tmpfs file systems under a test's tmp_path: a real full disk, a real read-only folder."""

    def __init__(self, root):
        self.root, self.mounted = root, []

    def mount(self, name: str = "fs", size: str = "64k", read_only: bool = False):
        """A new folder `name` that is its own tmpfs of `size`; skips the test where mounting is not
        permitted (not root, no mount(8), a container without the capability)."""
        if os.geteuid() != 0 or shutil.which("mount") is None:
            pytest.skip("mounting a tmpfs needs root and mount(8)")
        path = self.root / name
        path.mkdir()
        options = f"size={size}" + (",ro" if read_only else "")
        done = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(path)],
                              capture_output=True)
        if done.returncode != 0:
            pytest.skip(f"mounting a tmpfs is not permitted here: {done.stderr.decode().strip()}")
        self.mounted.append(path)
        return path

    def remount(self, path, options: str) -> None:
        """Change a mounted tmpfs's options ("size=1m", "ro", "rw")."""
        subprocess.run(["mount", "-o", f"remount,{options}", str(path)], check=True, capture_output=True)

    def unmount_all(self) -> None:
        for path in reversed(self.mounted):
            subprocess.run(["umount", "-l", str(path)], capture_output=True)


@pytest.fixture
def tmpfs(tmp_path):
    """A Tmpfs whose file systems are unmounted after the test."""
    helper = Tmpfs(tmp_path)
    yield helper
    helper.unmount_all()
