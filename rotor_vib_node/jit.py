"""numba, where it is installed.

``njit`` and ``parallel_njit`` with an on-disk cache that cannot go stale.

Without numba (or with ``ROTOR_VIB_NO_NUMBA=1``) both decorators return the function unchanged and
the same code runs interpreted (tests compare the two).

Why a cache directory of our own: numba keys a cached function on its own source file only. The
stepping kernel (``solver/fastkernel.py``) calls the force functions of every support kind
(``model/supports/*.py``) and the dispatch in ``solver/kernel.py``; editing one of those would
leave the cached kernel with the old code inlined (numba issue #6845). So every compiled function
of the package caches under a directory named by a hash of all files that hold compiled code: a
change to any of them compiles afresh, and unchanged sources reuse the cache across clones and
installs. The directory is ``$NUMBA_CACHE_DIR/rotor_vib-<hash>`` if the user set
``NUMBA_CACHE_DIR``, else ``$XDG_CACHE_HOME/rotor_vib/numba-<hash>`` (``~/.cache``), else a
temporary directory.

Import this module before defining any compiled function (the cache location is fixed when a
function is decorated).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path
import tempfile

_PACKAGE = Path(__file__).resolve().parent
# every file that defines or is inlined into a compiled function
COMPILED_SOURCES = (
    'jit.py',
    'solver/kernel.py',
    'solver/fastkernel.py',
    'solver/kernel_profile.py',
    'solver/modalkernel.py',
    'model/supports/*.py',
    'model/faults/crack.py',
)


def source_hash() -> str:
    """SHA-1 (12 hex digits) over the package's compiled sources, in a fixed order."""
    h = hashlib.sha1()
    for pattern in COMPILED_SOURCES:
        for path in sorted(_PACKAGE.glob(pattern)):
            h.update(path.relative_to(_PACKAGE).as_posix().encode())
            h.update(path.read_bytes())
    return h.hexdigest()[:12]


def cache_dir(environ=os.environ) -> Path:
    """Return the cache directory for the current sources (module docstring), created if needed."""
    tag = source_hash()
    if environ.get('NUMBA_CACHE_DIR'):
        candidates = [Path(environ['NUMBA_CACHE_DIR']) / f'rotor_vib-{tag}']
    else:
        base = Path(environ.get('XDG_CACHE_HOME') or Path.home() / '.cache')
        candidates = [base / 'rotor_vib' / f'numba-{tag}']
    candidates.append(Path(tempfile.gettempdir()) / f'rotor_vib-numba-{os.getuid()}-{tag}')
    for path in candidates:
        try:
            path.mkdir(parents=True, exist_ok=True)
            if os.access(path, os.W_OK):
                return path
        except OSError:
            continue
    raise OSError(f'no writable numba cache directory among {", ".join(map(str, candidates))}')


def cache_is_warm(environ=os.environ) -> bool:
    """Return whether the current sources' kernels are in the cache (else a first run compiles)."""
    try:
        return any(cache_dir(environ).rglob('*.nbi'))
    except OSError:
        return False


try:  # pragma: no cover - exercised by whichever path is installed
    if os.environ.get('ROTOR_VIB_NO_NUMBA') == '1':
        raise ImportError
    import numba
    from numba import njit as _njit
    from numba import prange

    HAVE_NUMBA = True
    try:
        _CACHE_DIR = str(cache_dir())
    except OSError:  # nowhere to write: compile in every process rather than fail
        _CACHE_DIR = None

    def _compile(options, f):
        # numba picks a function's cache location when it is decorated; set ours just for that
        # moment so that other libraries' numba caches in the same process stay where they were
        if _CACHE_DIR is None:
            return _njit(**options)(f)
        old = numba.config.CACHE_DIR
        numba.config.CACHE_DIR = _CACHE_DIR
        try:
            return _njit(cache=True, **options)(f)
        finally:
            numba.config.CACHE_DIR = old

    def njit(f=None, *, inline=False):
        """Compile ``f`` in nopython mode, cached on disk (module docstring).

        ``@njit(inline=True)``: numba inlines the function into its callers (small force functions
        called in the innermost loop).
        """
        if f is None:
            return lambda g: njit(g, inline=inline)
        options = {'inline': 'always'} if inline else {}
        return _compile(options, f)

    def parallel_njit(f):
        """Compile ``f`` with ``prange`` loops run in numba threads, cached on disk."""
        return _compile({'parallel': True}, f)
except ImportError:  # pragma: no cover
    HAVE_NUMBA = False
    prange = range

    def njit(f=None, *, inline=False):
        """No numba: ``f`` runs interpreted."""
        return f if f is not None else (lambda g: g)

    parallel_njit = njit
