"""certify.spec.digest: the digest hashlib gives, without importing hashlib."""

from __future__ import annotations

import hashlib

import pytest

from certify.spec.digest import sha256_hex


@pytest.mark.parametrize("data", [b"", b"abc", "é∞".encode(), bytes(range(256)) * 4099])
def test_sha256_hex_is_hashlibs(data: bytes) -> None:
    assert sha256_hex(data) == hashlib.sha256(data).hexdigest()
