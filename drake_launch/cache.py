"""Where drake-launch keeps what it computes once and reuses: rendered model folders,
BEM coefficients, compiled kernels.

`cache_dir(kind)` is ``$DRAKE_LAUNCH_CACHE/<kind>`` when that variable is set, else the
user's cache folder (platformdirs: ``~/.cache/drake-launch/<kind>`` on Linux). Nothing
here is needed for correctness: a missing cache is rebuilt.

The numba kernels (``cache=True``) are kept in ``cache_root()/kernels`` (numba's
``NUMBA_CACHE_DIR``, set by `configure_kernel_cache` when the package is imported, unless
the user set it): a folder the user can write, also when the package is installed into a
read-only site-packages, and never inside a checkout. `compile_notice` tells when a kernel
is really being compiled (a cache miss), so that a first run can say so.
"""

from __future__ import annotations

import contextlib
import os
import sys
from pathlib import Path

ENV = "DRAKE_LAUNCH_CACHE"
NUMBA_ENV = "NUMBA_CACHE_DIR"


def cache_root() -> Path:
    """The cache's root folder (not created)."""
    env = os.environ.get(ENV)
    if env:
        return Path(env).expanduser()
    import platformdirs

    return Path(platformdirs.user_cache_dir("drake-launch"))


def cache_dir(kind: str) -> Path:
    """``cache_root() / kind``, created if missing."""
    d = cache_root() / kind
    d.mkdir(parents=True, exist_ok=True)
    return d


def check_cache() -> None:
    """Refuse (DrakeLaunchError naming the variable that chose it) a cache folder that
    cannot be created or written: ``$DRAKE_LAUNCH_CACHE`` (or the user's cache folder)
    and ``$NUMBA_CACHE_DIR``. Checked before a command computes anything: a BEM solve
    would otherwise be lost at its end, and numba would fall back to writing its kernels
    inside the package's source folders."""
    import tempfile

    from drake_launch.errors import DrakeLaunchError

    user_numba = os.environ.get(NUMBA_ENV) != str(cache_root() / "kernels")
    for folder, var in ((cache_root(), ENV), (kernel_cache_dir(),
                                              NUMBA_ENV if user_numba else ENV)):
        try:
            folder.mkdir(parents=True, exist_ok=True)
            with tempfile.TemporaryFile(dir=folder):
                pass
        except OSError as exc:
            chosen = f"{var}={os.environ[var]}" if os.environ.get(var) else "the user's cache"
            raise DrakeLaunchError(
                f"{chosen}: the cache folder {folder} cannot be used ({exc.strerror or exc}); "
                f"set {var} to a folder you can write") from None


def kernel_cache_dir() -> Path:
    """Where numba keeps the compiled kernels: ``$NUMBA_CACHE_DIR`` if set, else
    ``cache_root()/kernels`` (not created: numba creates it on its first write)."""
    env = os.environ.get(NUMBA_ENV)
    return Path(env).expanduser() if env else cache_root() / "kernels"


def configure_kernel_cache() -> None:
    """Point numba's on-disk kernel cache at `kernel_cache_dir` unless ``NUMBA_CACHE_DIR``
    is already set. Called when ``drake_launch`` is imported, before any kernel module
    imports numba; if numba's configuration was already loaded, it is updated too."""
    if os.environ.get(NUMBA_ENV):
        return
    d = str(cache_root() / "kernels")
    os.environ[NUMBA_ENV] = d
    config = sys.modules.get("numba.core.config")
    if config is not None:
        config.CACHE_DIR = d


@contextlib.contextmanager
def compile_notice(callback):
    """Within the block, call ``callback()`` once, when the first numba kernel starts to
    compile (numba's ``numba:compile`` event fires on a cache miss only: loading a cached
    kernel does not count). Yields a list that holds True once a compilation happened."""
    from numba.core import event

    fired: list[bool] = []

    class _FirstCompile(event.Listener):
        def on_start(self, ev):
            if not fired:
                fired.append(True)
                callback()

        def on_end(self, ev):
            pass

    with event.install_listener("numba:compile", _FirstCompile()):
        yield fired
