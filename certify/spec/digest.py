"""SHA-256 hex digests of plant files and certificate texts, without hashlib's start-up.

``import hashlib`` loads OpenSSL's bindings (``_hashlib``, ~5 ms, 2 % of ``certify check``);
CPython's own SHA-256 module (``_sha256`` up to 3.11, ``_sha2`` from 3.12) gives the same
digest.  hashlib is the fallback where neither exists.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

__all__ = ["sha256_hex"]


def _constructor() -> Callable[[bytes], Any]:
    try:
        from _sha2 import sha256  # type: ignore[import-not-found, unused-ignore]
    except ImportError:
        try:
            from _sha256 import sha256  # type: ignore[import-not-found, unused-ignore]
        except ImportError:
            from hashlib import sha256
    return sha256  # type: ignore[no-any-return, unused-ignore]


_SHA256 = _constructor()


def sha256_hex(data: bytes) -> str:
    """The SHA-256 digest of ``data`` as 64 lower-case hex digits."""
    return str(_SHA256(data).hexdigest())
