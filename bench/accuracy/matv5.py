"""A minimal reader for uncompressed MATLAB v5 files (numeric matrices only), numpy only.

Enough for NinaPro DB1's `S*_A1_E1.mat` (double and uint8 matrices, each a zlib-compressed
element despite the data README saying uncompressed; no cells or structs). `load(path)` returns {name: ndarray} with MATLAB's column-major layout
turned into ordinary (rows, cols) arrays.
"""
import struct
import zlib

import numpy as np

_MI = {1: 'i1', 2: 'u1', 3: 'i2', 4: 'u2', 5: 'i4', 6: 'u4', 7: 'f4', 9: 'f8', 12: 'i8', 13: 'u8'}
MI_MATRIX = 14
MI_COMPRESSED = 15


def _tag(buf, pos, endian):
    """(type, nbytes, data_start, next_pos) of the data element at `pos`."""
    (word,) = struct.unpack_from(endian + 'I', buf, pos)
    if word >> 16:  # small data element: type and size in one word, data in the next 4 bytes
        return word & 0xFFFF, word >> 16, pos + 4, pos + 8
    typ, n = struct.unpack_from(endian + 'II', buf, pos)
    start = pos + 8
    # Compressed elements are not padded to 8 bytes; every other element is.
    return typ, n, start, start + n + (0 if typ == MI_COMPRESSED else -n % 8)


def _numeric(buf, typ, n, start, endian):
    return np.frombuffer(buf, dtype=np.dtype(endian + _MI[typ]), count=n // np.dtype(_MI[typ]).itemsize, offset=start)


def _matrix(buf, start, end, endian):
    pos = start
    typ, n, s, pos = _tag(buf, pos, endian)  # array flags
    flags = _numeric(buf, typ, n, s, endian)
    klass = int(flags[0]) & 0xFF
    typ, n, s, pos = _tag(buf, pos, endian)  # dimensions
    dims = [int(d) for d in _numeric(buf, typ, n, s, endian)]
    typ, n, s, pos = _tag(buf, pos, endian)  # name
    name = bytes(buf[s:s + n]).decode('latin-1')
    if klass > 15 or klass in (1, 2, 3, 4, 5):  # cell, struct, object, char, sparse: skipped
        return name, None
    typ, n, s, pos = _tag(buf, pos, endian)  # real part
    values = _numeric(buf, typ, n, s, endian).astype(np.float64 if typ in (7, 9) else _MI[typ])
    return name, values.reshape(dims[::-1]).T if len(dims) == 2 else values.reshape(dims, order='F')


def load(path):
    """{variable name: ndarray} of the numeric matrices of a MAT v5 file."""
    with open(path, 'rb') as f:
        buf = f.read()
    if not buf[:6].startswith(b'MATLAB'):
        raise ValueError(f'{path}: not a MAT v5 file')
    endian = '<' if buf[126:128] == b'IM' else '>'
    out = {}
    pos = 128
    while pos + 8 <= len(buf):
        typ, n, s, nxt = _tag(buf, pos, endian)
        if typ == MI_COMPRESSED:
            inner = zlib.decompress(buf[s:s + n])
            ityp, inn, istart, _ = _tag(inner, 0, endian)
            if ityp == MI_MATRIX:
                name, arr = _matrix(inner, istart, istart + inn, endian)
                if arr is not None:
                    out[name] = arr
        elif typ == MI_MATRIX:
            name, arr = _matrix(buf, s, s + n, endian)
            if arr is not None:
                out[name] = arr
        pos = nxt
    return out
