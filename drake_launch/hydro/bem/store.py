"""Where BEM Datasets are kept: NetCDF3 files, shipped or cached, named by the request's key.

A Dataset is written with xarray's scipy engine (NetCDF3, no HDF5 library needed). NetCDF
has no complex type: complex variables get a leading ``complex`` dimension ['re', 'im'],
Capytaine's own layout, written in plain xarray so that reading needs neither Capytaine nor
its compiled Green function. A file is named ``<name>-<key[:16]>.nc`` and holds the key.
Lookup (`bem_dataset`): the shipped files (`models/bem/`), then the cache folder
(``$DRAKE_LAUNCH_CACHE/bem``, else the user's cache folder), else a Capytaine solve, written
there atomically. A file whose stored key is not the request's is refused (`BemCacheError`).
"""

from __future__ import annotations

import functools
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from drake_launch.errors import DrakeLaunchError
from drake_launch.hydro.bem.request import KEY_ATTR, BemRequest
from drake_launch.hydro.bem.solve import compute_bem

#: Folder (in `models/`) of the precomputed files of the default scenario.
SHIPPED_SUBDIR = "bem"
#: Environment variable naming the drake-launch cache root (BEM files go to its `bem/`).
CACHE_ENV = "DRAKE_LAUNCH_CACHE"
#: NetCDF engine: xarray's scipy backend (NetCDF3), always present with scipy.
NETCDF_ENGINE = "scipy"


class BemCacheError(DrakeLaunchError):
    """A stored BEM file does not belong to the request that looked it up, or is unreadable."""


def separate_complex(ds):
    """Complex variables → real with a leading ``complex`` dimension ['re', 'im']: the
    layout of ``capytaine.io.xarray.separate_complex_values``, in plain xarray."""
    import xarray as xr

    out = ds.copy()
    for name in list(out.data_vars):
        da = out[name]
        if np.iscomplexobj(da.values):
            out[name] = xr.concat([da.real, da.imag], dim="complex").transpose(
                "complex", *da.dims)
    if any("complex" in out[v].dims for v in out.data_vars):
        out = out.assign_coords(complex=["re", "im"])
    return out


def merge_complex(ds):
    """Inverse of :func:`separate_complex` (also reads Capytaine's own NetCDF files)."""
    if "complex" not in ds.dims:
        return ds
    out = ds.copy()
    for name in list(out.data_vars):
        da = out[name]
        if "complex" in da.dims:
            out[name] = da.sel(complex="re", drop=True) + 1j * da.sel(complex="im", drop=True)
    return out.drop_vars("complex")


def _netcdf_ready(ds):
    """Separate complex values and make the dof labels plain strings (as Capytaine's own
    ``save_dataset_as_netcdf`` does: they are pandas categoricals)."""
    out = separate_complex(ds)
    for c in ("radiating_dof", "influenced_dof"):
        if c in out.coords:
            out = out.assign_coords({c: np.asarray(out[c].values).astype(str)})
    attrs = {}
    for k, v in out.attrs.items():  # NetCDF3 attributes: numbers, strings, 1-D arrays
        if isinstance(v, (bool, np.bool_)):
            v = int(v)
        attrs[k] = v
    out.attrs = attrs
    return out


def write_dataset(ds, path) -> Path:
    """Write ``ds`` (complex values allowed) to ``path`` atomically: temporary file in the
    same folder, then ``os.replace``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        _netcdf_ready(ds).to_netcdf(tmp, engine=NETCDF_ENGINE, format="NETCDF3_64BIT")
        os.chmod(tmp, 0o644)  # mkstemp makes it private; a cache or shipped file is not
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


READ_MEMO_SETTLE = 2.0  # [s] a file modified more recently than this is always read


def read_dataset(path, expected_key: str | None = None):
    """Read a stored Dataset (complex values merged, fully loaded, file closed). With
    ``expected_key``, a file whose stored key differs is refused. A file read before and
    unchanged since is not read again (a deep copy of what was read is returned)."""
    path = Path(path)
    try:
        st = path.stat()
    except OSError:
        st = None
    if st is None or time.time() - st.st_mtime < READ_MEMO_SETTLE:
        return _read_dataset(path, expected_key)  # changed moments ago: times tick coarsely
    return _read_kept(str(path.resolve()), st.st_ino, st.st_mtime_ns, st.st_ctime_ns,
                      st.st_size, expected_key, str(path)).copy(deep=True)


@functools.lru_cache(maxsize=16)
def _read_kept(path: str, ino: int, mtime_ns: int, ctime_ns: int, size: int,
               expected_key: str | None, shown: str):
    """`_read_dataset`, kept by the file's resolved path, inode, times and size and the key
    asked for (as `geometry.hull` keeps meshes): a sweep's worker reads the same files for
    launch after launch (~0.06 s each). A file rewritten in place has new times, one
    replaced (`write_dataset` renames a temporary file over it) a new inode: either is
    read again."""
    return _read_dataset(Path(shown), expected_key)


def _read_dataset(path: Path, expected_key: str | None):
    """`read_dataset`, from the file."""
    import xarray as xr

    try:
        with xr.open_dataset(path, engine=NETCDF_ENGINE) as f:
            ds = f.load()
    except Exception as exc:  # unreadable or truncated file
        raise BemCacheError(f"{path}: not a readable BEM dataset ({exc})") from None
    ds = merge_complex(ds)
    for c in ("radiating_dof", "influenced_dof"):
        if c in ds.coords:
            ds = ds.assign_coords({c: np.asarray(ds[c].values).astype(str)})
    if expected_key is not None:
        stored = ds.attrs.get(KEY_ATTR)
        if stored != expected_key:
            raise BemCacheError(
                f"{path}: stored key {str(stored)[:16]}... does not match the request's "
                f"{expected_key[:16]}... (a different hull, pose, water or mesh); delete "
                "the file or recompute")
    return ds


def shipped_dir() -> Path:
    """`models/bem/`: next to the package in a checkout, or the installed data package."""
    from drake_launch.model.sdf import models_dir

    return models_dir() / SHIPPED_SUBDIR


def default_cache_dir() -> Path:
    """$DRAKE_LAUNCH_CACHE/bem if set, else the user's cache folder (platformdirs:
    ~/.cache/drake-launch/bem on Linux, ~/Library/Caches/drake-launch/bem on macOS)."""
    root = os.environ.get(CACHE_ENV)
    if root:
        return Path(root).expanduser() / "bem"
    import platformdirs

    return Path(platformdirs.user_cache_dir("drake-launch", appauthor=False)) / "bem"


def find_stored(request: BemRequest, cache: Path | None = None) -> Path | None:
    """The stored file of ``request`` (shipped first, then the cache), or None."""
    for folder in (shipped_dir(), Path(cache) if cache is not None else default_cache_dir()):
        p = folder / request.file_name
        if p.is_file():
            return p
    return None


def bem_dataset(request: BemRequest, cache_dir: Path | None = None, progress: bool = False):
    """(Dataset, path, computed): the stored Dataset of ``request``, or a new solve written
    to the cache folder (module docstring)."""
    folder = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    found = find_stored(request, folder)
    if found is not None:
        return read_dataset(found, request.key), found, False
    ds = compute_bem(request, progress=progress)
    path = write_dataset(ds, folder / request.file_name)
    return ds, path, True

