"""hodgeio - read a hodge stream in Python, independently of the C code.

The stream is a concatenation of Matrix Market objects; each one is handed
to scipy.io.mmread unchanged, so these tests also prove that scipy reads
what the commands write.
"""
import io
import sys

import scipy.io
import scipy.sparse


def split(text):
    """Yield (meta, object text) per object of a stream."""
    chunks, cur = [], []
    for line in text.splitlines(keepends=True):
        if line.startswith("%hodge end"):
            continue  # the stream's end marker (hodge.5), not an object's
        if line.startswith("%%MatrixMarket") and cur:
            chunks.append("".join(cur))
            cur = []
        cur.append(line)
    if cur:
        chunks.append("".join(cur))
    for ch in chunks:
        meta = {}
        for line in ch.splitlines():
            if line.startswith("%hodge "):
                for kv in line.split()[1:]:
                    k, v = kv.split("=", 1)
                    meta[k] = v
        yield meta, ch


def load(path_or_text):
    """Dict name -> (meta, matrix) of a stream file (or '-' for stdin)."""
    if path_or_text == "-":
        text = sys.stdin.read()
    else:
        with open(path_or_text) as f:
            text = f.read()
    out = {}
    for meta, ch in split(text):
        m = scipy.io.mmread(io.StringIO(ch))
        if scipy.sparse.issparse(m):
            m = m.tocsr()
        out[meta.get("name", "")] = (meta, m)
    return out
