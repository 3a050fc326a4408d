#!/usr/bin/env python3
"""Opens every output file of a run folder the way its readers would, and reads all of it.

  open_outputs.py FOLDER...

By extension: .vtu (the XML header, then every appended array decompressed with zlib and its
size checked against the points, cells and components the header declares), .pvd (XML, every
dataset it lists exists), .json (parses), .csv (a header, and rows of as many numbers or words), .png
(signature, chunk CRCs, IEND last), .tif (gdalinfo -checksum reads every pixel), .geojson
(ogrinfo reads every feature), .h5 (h5ls -r lists every object; the HDF5 signature when h5ls
is missing), .md (UTF-8 text). Prints one line per file that fails, a tally, and exits 1 on any
failure or when a folder holds no file at all.
"""

import csv
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zlib

SIZES = {"Int8": 1, "UInt8": 1, "Int16": 2, "UInt16": 2, "Int32": 4, "UInt32": 4,
         "Int64": 8, "UInt64": 8, "Float32": 4, "Float64": 8}


def check_vtu(path):
    data = open(path, "rb").read()
    mark = data.find(b"<AppendedData")
    start = data.find(b"_", mark) + 1 if mark >= 0 else -1
    end = data.rfind(b"</AppendedData>")
    if mark < 0 or start <= 0 or end < start:
        header = data
        appended = b""
    else:
        header = data[:start - 1] + b"</AppendedData></VTKFile>"
        appended = data[start:end]
    root = ET.fromstring(header)
    if root.tag != "VTKFile":
        raise ValueError("not a VTKFile")
    head = root.get("header_type", "UInt32")
    hsize = SIZES[head]
    hfmt = "<" + ("Q" if hsize == 8 else "I")
    compressed = root.get("compressor") is not None
    piece = root.find("./UnstructuredGrid/Piece")
    if piece is None:
        raise ValueError("no UnstructuredGrid Piece")
    counts = {"PointData": int(piece.get("NumberOfPoints")), "Points": int(piece.get("NumberOfPoints")),
              "CellData": int(piece.get("NumberOfCells")), "Cells": None, "FieldData": None}
    arrays = 0
    for parent in root.iter():
        for da in parent.findall("DataArray"):
            if da.get("format") != "appended":
                continue
            offset = int(da.get("offset"))
            blob = read_block(appended, offset, hsize, hfmt, compressed)
            size = SIZES[da.get("type")]
            expected = counts.get(parent.tag)
            comps = int(da.get("NumberOfComponents", "1"))
            if expected is not None and len(blob) != expected * comps * size:
                raise ValueError(f"array {da.get('Name')}: {len(blob)} bytes, expected "
                                 f"{expected} x {comps} x {size}")
            if len(blob) % size:
                raise ValueError(f"array {da.get('Name')}: {len(blob)} bytes, not whole values")
            if da.get("type").startswith("Float"):
                vals = struct.unpack("<%d%s" % (len(blob) // size, "d" if size == 8 else "f"), blob)
                if any(math.isinf(v) for v in vals):
                    raise ValueError(f"array {da.get('Name')} holds an infinity")
            arrays += 1
    if arrays == 0:
        raise ValueError("no appended arrays")


def read_block(appended, offset, hsize, hfmt, compressed):
    if not compressed:
        (n,) = struct.unpack_from(hfmt, appended, offset)
        return appended[offset + hsize:offset + hsize + n]
    nblocks, block, last = struct.unpack_from(hfmt[0] + hfmt[1] * 3, appended, offset)
    sizes = struct.unpack_from(hfmt[0] + hfmt[1] * nblocks, appended, offset + 3 * hsize)
    pos = offset + (3 + nblocks) * hsize
    out = bytearray()
    for k, s in enumerate(sizes):
        chunk = zlib.decompress(appended[pos:pos + s])
        want = last if (k == nblocks - 1 and last) else block
        if len(chunk) != want:
            raise ValueError(f"block {k}: {len(chunk)} bytes, expected {want}")
        out += chunk
        pos += s
    return bytes(out)


def check_pvd(path):
    root = ET.parse(path).getroot()
    sets = root.findall("./Collection/DataSet")
    if not sets:
        raise ValueError("lists no dataset")
    for ds in sets:
        f = os.path.join(os.path.dirname(path), ds.get("file"))
        if not os.path.isfile(f):
            raise ValueError(f"lists {ds.get('file')}, which does not exist")


def check_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or not rows[0]:
        raise ValueError("no header")  # a header alone is an empty table (a dry case's run-up)
    width = len(rows[0])
    for k, row in enumerate(rows[1:], start=2):
        if len(row) != width:
            raise ValueError(f"line {k}: {len(row)} fields, header has {width}")
        for v in row:
            try:
                float(v)
            except ValueError:
                if not v.replace("_", "").replace("-", "").isalnum():
                    raise ValueError(f"line {k}: {v!r} is neither a number nor a word")


def check_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("no PNG signature")
    pos, last = 8, b""
    while pos < len(data):
        (n,) = struct.unpack_from(">I", data, pos)
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + n]
        (crc,) = struct.unpack_from(">I", data, pos + 8 + n)
        if zlib.crc32(kind + body) & 0xFFFFFFFF != crc:
            raise ValueError(f"chunk {kind!r}: bad CRC")
        pos += 12 + n
        last = kind
    if last != b"IEND":
        raise ValueError("does not end with IEND")


def run_tool(args):
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0 or "ERROR" in r.stderr:
        raise ValueError((r.stderr.strip() or r.stdout.strip()).splitlines()[-1])


def check_h5(path):
    if shutil.which("h5ls"):
        run_tool(["h5ls", "-r", path])
    elif open(path, "rb").read(8) != b"\x89HDF\r\n\x1a\n":
        raise ValueError("no HDF5 signature")


CHECKS = {
    ".vtu": check_vtu, ".pvd": check_pvd, ".json": lambda p: json.load(open(p)),
    ".csv": check_csv, ".png": check_png, ".h5": check_h5,
    ".tif": lambda p: run_tool(["gdalinfo", "-checksum", p]),
    ".geojson": lambda p: run_tool(["ogrinfo", "-ro", "-al", p]),
    ".md": lambda p: open(p, encoding="utf-8").read(),
}


def main():
    failed = opened = 0
    for folder in sys.argv[1:]:
        for base, _, files in os.walk(folder):
            for name in sorted(files):
                path = os.path.join(base, name)
                ext = os.path.splitext(name)[1]
                if ext not in CHECKS:
                    continue
                try:
                    CHECKS[ext](path)
                    opened += 1
                except Exception as e:  # every failure is a line of the report
                    print(f"FAIL: {path}: {e}")
                    failed += 1
    print(f"open_outputs: {opened} files opened, {failed} failed")
    sys.exit(1 if failed or opened == 0 else 0)


if __name__ == "__main__":
    main()
