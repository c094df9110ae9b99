"""A TensorFlow checkpoint (tensor bundle) reader in pure Python, for the DeepMimic walk policy
shipped in pybullet_data (train_locomotion.py's warm start), so that TensorFlow is not needed.

A bundle is two files: prefix.data-00000-of-00001, the tensors' bytes one after the other, and
prefix.index, a LevelDB table (uncompressed blocks of prefix-compressed (key, value) entries, a
48-byte footer) that maps each tensor's name to a BundleEntryProto (protobuf fields: dtype 1,
shape 2, offset 4, size 5) locating its bytes in the data file.
"""
import struct

import numpy as np

from common.io import DataError

FOOTER_SIZE = 48          # bytes: a LevelDB table's footer (metaindex and index block handles)
DT_FLOAT = 1              # TensorFlow's DataType enum value of float32
# BundleEntryProto fields, and TensorShapeProto's dim (2) and Dim's size (1)
ENTRY_DTYPE, ENTRY_SHAPE, ENTRY_OFFSET, ENTRY_SIZE = 1, 2, 4, 5
SHAPE_DIM, DIM_SIZE = 2, 1


def _varint(b, i):
    """A base-128 varint of bytes b at i -> (value, index after it)."""
    r = s = 0
    while True:
        c = b[i]; i += 1
        r |= (c & 0x7F) << s; s += 7
        if c < 0x80:
            return r, i


def _block(b):
    """Entries of a LevelDB-table block: (key, value) with prefix-compressed keys."""
    n = struct.unpack_from("<I", b, len(b) - 4)[0]                 # number of restart points
    end, i, key, out = len(b) - 4 - 4 * n, 0, b"", []
    while i < end:
        shared, i = _varint(b, i); own, i = _varint(b, i); size, i = _varint(b, i)
        key = key[:shared] + b[i:i + own]; i += own
        out.append((key, b[i:i + size])); i += size
    return out


def _proto(b):
    """Protobuf wire format -> {field: [values]} (varints and length-delimited bytes)."""
    i, f = 0, {}
    while i < len(b):
        tag, i = _varint(b, i)
        kind = tag & 7
        if kind == 0:                                               # varint
            v, i = _varint(b, i)
        elif kind == 2:                                             # length-delimited
            n, i = _varint(b, i); v = b[i:i + n]; i += n
        elif kind == 5:                                             # 32-bit
            v = b[i:i + 4]; i += 4
        elif kind == 1:                                             # 64-bit
            v = b[i:i + 8]; i += 8
        else:
            raise ValueError(f"unsupported protobuf wire type {kind}")
        f.setdefault(tag >> 3, []).append(v)
    return f


def read_tf_bundle(prefix):
    """{name: float32 array} of the float tensors of a TensorFlow checkpoint (prefix.index +
    prefix.data-00000-of-00001)."""
    try:
        with open(prefix + ".index", "rb") as f:
            index = f.read()
        with open(prefix + ".data-00000-of-00001", "rb") as f:
            data = f.read()
        footer, i = index[-FOOTER_SIZE:], 0
        for _ in range(2):                               # the metaindex handle (offset, size): skipped
            _, i = _varint(footer, i)
        off, i = _varint(footer, i)                      # the index block's handle
        size, _ = _varint(footer, i)
        tensors = {}
        for _, handle in _block(index[off:off + size]):  # one handle per data block
            boff, j = _varint(handle, 0)
            bsize, _ = _varint(handle, j)
            if index[boff + bsize] != 0:                 # the block trailer's compression type
                raise ValueError("compressed index blocks are not supported")
            for key, val in _block(index[boff:boff + bsize]):
                e = _proto(val)
                if not key or e.get(ENTRY_DTYPE, [0])[0] != DT_FLOAT:   # header entry, non-float tensors
                    continue
                dims = _proto(e[ENTRY_SHAPE][0]).get(SHAPE_DIM, []) if ENTRY_SHAPE in e else []
                shape = [_proto(d).get(DIM_SIZE, [0])[0] for d in dims]
                o, n = e.get(ENTRY_OFFSET, [0])[0], e.get(ENTRY_SIZE, [0])[0]
                tensors[key.decode()] = np.frombuffer(data[o:o + n], "<f4").reshape(shape).copy()
        return tensors
    except (OSError, ValueError, IndexError, struct.error) as e:
        raise DataError(f"{prefix}: not a readable TensorFlow checkpoint ({e})") from None
