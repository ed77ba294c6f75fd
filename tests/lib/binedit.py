"""binedit - damage one binary object of a stream, for the tests
(hodge.5, Binary objects), written without the suite's reader.

usage: binedit.py IN OUT NAME K row|col|value X   entry K (1-based) of
                                                   object NAME set to X
       binedit.py IN OUT NAME cut N               the stream cut N bytes
                                                   before NAME's last byte
       binedit.py IN OUT NAME layout              print where NAME's
                                                   entries start and end
"""
import struct
import sys


def objects(data):
    """(name, banner words, rows, cols, nnz, start, end) of each binary
    object, start..end its entries' bytes."""
    pos, out = 0, []
    while pos < len(data):
        nl = data.index(b"\n", pos)
        line = data[pos:nl].decode("ascii")
        pos = nl + 1
        if not line.startswith("%%HodgeBinary"):
            continue
        words = line.split()[1:]
        name = None
        while True:
            nl = data.index(b"\n", pos)
            h = data[pos:nl].decode("ascii")
            pos = nl + 1
            if h.startswith("%hodge "):
                for kv in h.split()[1:]:
                    if kv.startswith("name="):
                        name = kv[5:]
            elif not h.startswith("%"):
                break
        size = [int(x) for x in h.split()]
        if words[1] == "coordinate":
            n, rec = size[2], 16
        else:
            n = size[0] * size[1]
            if words[3] == "symmetric":
                n = size[0] * (size[0] + 1) // 2
            rec = 8
        out.append((name, words, size, pos, pos + n * rec, rec))
        pos += n * rec
    return out


def main():
    src, dst, name = sys.argv[1:4]
    if sys.argv[4] in ("cut", "layout"):
        what = sys.argv[4]
        arg = sys.argv[5:]
    else:
        what = sys.argv[5]
        arg = [sys.argv[4], sys.argv[6]]
    data = bytearray(open(src, "rb").read())
    obj = [o for o in objects(bytes(data)) if o[0] == name]
    if not obj:
        sys.exit("binedit: no binary object '%s'" % name)
    _, words, size, start, end, rec = obj[-1]
    if what == "layout":
        print(start, end, rec)
        return
    if what == "cut":
        data = data[:end - int(arg[0])]
    else:
        k = int(arg[0]) - 1
        x = arg[1]
        p = start + k * rec
        if what == "value":
            p += 8 if rec == 16 else 0
            data[p:p + 8] = struct.pack("<d", float(x))
        else:
            p += 0 if what == "row" else 4
            data[p:p + 4] = struct.pack("<I", int(x))
    open(dst, "wb").write(bytes(data))


if __name__ == "__main__":
    main()
