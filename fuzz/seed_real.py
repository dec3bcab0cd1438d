#!/usr/bin/env python3
"""Copies small real files (< 2 MB) from a data directory into the writable fuzz corpora.

Usage: python3 fuzz/seed_real.py [DATA_DIR]   (default /work/shared/data)

Files that fit the run's `-max_len` are copied as they are. Longer ones would be cut at an
arbitrary byte by libFuzzer when it loads the corpus, so they are cut here instead into a valid
file of the same format (header counts rewritten to the records that fit): ASCII/binary PLY with
only a vertex element, XYZ, PTS, OBJ, OFF, PTX. Formats that cannot be shortened (PCD
binary_compressed) keep their first `max_len` bytes (header coverage only). Raw `.bin` records
get the column byte the `read_bin` target expects in front. LAS/LAZ and E57 are copied only
when they fit `LONG_MAX_LEN` (run those targets with `MAX_LEN=65536`, see FUZZING.md).
"""
import os
import re
import sys

DATA = sys.argv[1] if len(sys.argv) > 1 else "/work/shared/data"
HERE = os.path.dirname(os.path.abspath(__file__))
MAX_LEN = 4096
LONG_MAX_LEN = 65536
LIMIT = 2_000_000

PLY_SIZES = {"char": 1, "uchar": 1, "int8": 1, "uint8": 1, "short": 2, "ushort": 2, "int16": 2,
             "uint16": 2, "int": 4, "uint": 4, "int32": 4, "uint32": 4, "float": 4,
             "float32": 4, "double": 8, "float64": 8}


def files(exts):
    out = []
    for root, _, names in os.walk(DATA):
        if "licenses" in root.split(os.sep):
            continue
        for n in sorted(names):
            p = os.path.join(root, n)
            if any(n.lower().endswith(e) for e in exts) and os.path.getsize(p) < LIMIT:
                out.append(p)
    return sorted(out)


def lines_fitting(body, budget):
    """The longest prefix of `body` made of whole lines and at most `budget` bytes."""
    cut = body[:budget]
    k = cut.rfind(b"\n")
    return cut[: k + 1] if k >= 0 else b""


def shorten_ply(data):
    end = data.find(b"end_header")
    if end < 0:
        return None
    end = data.index(b"\n", end) + 1
    header = data[:end].decode("latin-1").splitlines(keepends=True)
    elems = [l for l in header if l.startswith("element")]
    if len(elems) != 1 or not elems[0].split()[1] == "vertex":
        return None
    props = [l.split() for l in header if l.startswith("property")]
    if any(p[1] == "list" for p in props):
        return None
    fmt = next(l.split()[1] for l in header if l.startswith("format"))
    count = int(elems[0].split()[2])
    room = MAX_LEN - end - 16
    if fmt == "ascii":
        body = lines_fitting(data[end:], room)
        n = min(count, body.count(b"\n"))
        body = b"".join(body.splitlines(keepends=True)[:n])
    else:
        rec = sum(PLY_SIZES[p[1]] for p in props)
        n = min(count, room // rec)
        body = data[end : end + n * rec]
    header = [f"element vertex {n}\n" if l.startswith("element") else l for l in header]
    return "".join(header).encode("latin-1") + body


def shorten_text(data, kind):
    if kind == "pts":
        first, _, rest = data.partition(b"\n")
        body = lines_fitting(rest, MAX_LEN - 16)
        return b"%d\n" % body.count(b"\n") + body
    if kind == "off":
        ls = data.splitlines(keepends=True)
        nv = int(ls[1].split()[0])
        head = ls[0] + b"%d 0 0\n"
        body = lines_fitting(b"".join(ls[2 : 2 + nv]), MAX_LEN - len(head) - 16)
        return head % sum(1 for l in body.splitlines() if l.strip()) + body
    if kind == "ptx":
        ls = data.splitlines(keepends=True)
        head = b"".join(ls[2:10])
        body = lines_fitting(b"".join(ls[10:]), MAX_LEN - len(head) - 32)
        return b"%d\n1\n" % body.count(b"\n") + head + body
    if kind == "obj":
        # Keep a few of the leading comment lines, then the vertices.
        ls = data.splitlines(keepends=True)
        ls = [l for k, l in enumerate(ls) if k < 5 or not l.startswith(b"#")]
        return lines_fitting(b"".join(ls), MAX_LEN)
    return lines_fitting(data, MAX_LEN)  # xyz: no counts


def lzf_decompress(src):
    out = bytearray()
    i = 0
    while i < len(src):
        ctrl = src[i]
        i += 1
        if ctrl < 32:
            out += src[i : i + ctrl + 1]
            i += ctrl + 1
        else:
            n = ctrl >> 5
            if n == 7:
                n += src[i]
                i += 1
            ref = len(out) - ((ctrl & 0x1F) << 8) - src[i] - 1
            i += 1
            for k in range(n + 2):
                out.append(out[ref + k])
    return bytes(out)


def lzf_literals(data):
    """Valid LZF without back references (literal runs of at most 32 bytes)."""
    return b"".join(bytes([len(c) - 1]) + c for c in (data[k : k + 32] for k in range(0, len(data), 32)))


def shorten_pcd(data):
    """A binary_compressed PCD cut to the points that fit, as binary and binary_compressed."""
    k = data.find(b"DATA binary_compressed")
    if k < 0:
        return []
    end = data.index(b"\n", k) + 1
    header = data[:end].decode("latin-1").splitlines()
    get = lambda key: next(l.split()[1:] for l in header if l.startswith(key))
    sizes = [int(a) * int(b) for a, b in zip(get("SIZE"), get("COUNT"))]
    npts = int(get("POINTS")[0])
    csize = int.from_bytes(data[end : end + 4], "little")
    raw = lzf_decompress(data[end + 8 : end + 8 + csize])
    rec = sum(sizes)
    n = min(npts, (MAX_LEN - end - 64) // rec)
    cols, off = [], 0
    for sz in sizes:
        cols.append(raw[off : off + n * sz])
        off += npts * sz
    rows = b"".join(b"".join(c[i * sz : (i + 1) * sz] for c, sz in zip(cols, sizes)) for i in range(n))
    def head(kind):
        h = []
        for l in header:
            key = l.split()[0] if l.split() else ""
            h.append({"WIDTH": f"WIDTH {n}", "HEIGHT": "HEIGHT 1", "POINTS": f"POINTS {n}",
                      "DATA": f"DATA {kind}"}.get(key, l))
        return ("\n".join(h) + "\n").encode("latin-1")
    col_major = b"".join(cols)
    packed = lzf_literals(col_major)
    comp = head("binary_compressed") + len(packed).to_bytes(4, "little") + \
        len(col_major).to_bytes(4, "little") + packed
    return [("bin.pcd", head("binary") + rows), ("lzf.pcd", comp)]


def put(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "real_" + name), "wb") as f:
        f.write(data)
    print(f"{target:13} {len(data):6} real_{name}")


def main():
    for p in files([".ply"]):
        data = open(p, "rb").read()
        n = os.path.basename(p)
        if len(data) <= MAX_LEN:
            put("read_ply", n, data)
        else:
            short = shorten_ply(data)
            put("read_ply", n + ".head.ply" if short else n, short or data[:MAX_LEN])
    for p in files([".pcd"]):
        data = open(p, "rb").read()
        n = os.path.basename(p)
        if len(data) <= MAX_LEN:
            put("read_pcd", n, data)
            continue
        # The real PCD files beyond max_len are binary_compressed: their first points, as
        # binary and as binary_compressed (literal-only LZF, which the fuzzer then mutates).
        for suffix, short in shorten_pcd(data) or [("head.pcd", data[:MAX_LEN])]:
            put("read_pcd", n + "." + suffix, short)
    for target, exts in [("read_text", [".xyz", ".pts"]), ("read_obj_off", [".obj", ".off"]),
                         ("read_ptx", [".ptx"])]:
        for p in files(exts):
            data = open(p, "rb").read()
            n = os.path.basename(p)
            if len(data) <= MAX_LEN:
                put(target, n, data)
            else:
                kind = n.rsplit(".", 1)[1].lower()
                put(target, n + ".head." + kind, shorten_text(data, kind))
    for p in files([".bin"]):
        data = open(p, "rb").read()
        n = os.path.basename(p)
        # KITTI: x y z intensity; nuScenes: + ring index; SUN RGB-D: x y z r g b.
        cols = 5 if "nuscenes" in n else 6 if "sunrgbd" in n else 4
        rec = 4 * cols
        body = data[: (MAX_LEN - 1) // rec * rec]
        put("read_bin", n, bytes([0 if cols == 4 else cols]) + body)
    for target, exts in [("read_las", [".las", ".laz"]), ("read_e57", [".e57"])]:
        for p in files(exts):
            if os.path.getsize(p) <= LONG_MAX_LEN:
                put(target, os.path.basename(p), open(p, "rb").read())
            else:
                print(f"{target:13} skipped {p} (longer than {LONG_MAX_LEN})")


if __name__ == "__main__":
    main()
