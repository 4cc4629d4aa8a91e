"""A serialised FMU state as a value to edit by hand, and back (the layout of fmu/glue/src/state.rs): `FMUSTATE`,
the format version (u16), the GUID's length (u16) and bytes, the body's length (u64), an 8-byte checksum (the
first bytes of SHA-256 of GUID and body), the body (CBOR: the snapshot without the GUID, which the header holds).
Integers are little-endian."""

import hashlib
import struct

import cbor2

MAGIC = b"FMUSTATE"


def decode(blob):
    """(GUID, contents) of serialised state bytes."""
    data = bytes(blob)
    assert data[:8] == MAGIC, "not a serialised FMU state"
    (n,) = struct.unpack_from("<H", data, 10)
    guid = data[12:12 + n]
    (size,) = struct.unpack_from("<Q", data, 12 + n)
    body = data[12 + n + 16:]
    assert len(body) == size and hashlib.sha256(guid + body).digest()[:8] == data[12 + n + 8:12 + n + 16]
    return guid.decode(), cbor2.loads(body)


def encode(guid, contents, version=2):
    """The bytes of an edited state, header and checksum written anew (so that what refuses it is the model's
    own check of its contents)."""
    body = cbor2.dumps(contents)
    g = guid.encode()
    return MAGIC + struct.pack("<HH", version, len(g)) + g + struct.pack("<Q", len(body)) + \
        hashlib.sha256(g + body).digest()[:8] + body
