#!/usr/bin/env python3
"""Recover the undamaged prefix of a cytoquake trajectory whose segment is damaged.

    scripts/salvage_prefix.py RUN.h5 OUT.h5

The master RUN.h5 lists its segments in order (/_writer/segment, each RUN.h5.seg/%08d.h5) with
their seals (/_writer/seal_size, /_writer/seal_crc32; docs/trajectory-format.md, "Integrity").
Every segment is a complete HDF5 file of the same tables. This copies the records of the
segments before the first damaged or missing one into OUT.h5, a plain HDF5 file with the same
table layout (/<table>/<column>, ragged arrays with *_start / *_count rebased to OUT's arrays)
and the master's root attributes, and prints how many records of each table it recovered.
The master itself must be intact (its own seal is checked); it is small and rewritten at every
flush, so its damage is rarer than a segment's.
"""
import argparse
import os
import sys
import zlib

import h5py
import numpy as np

SEAL_BYTES = 512
MAGIC = b"cytoquake-seal 1 "


def seal_of(path):
    """(size, crc32) recorded in the file's user block, or None."""
    with open(path, "rb") as f:
        head = f.read(SEAL_BYTES)
    if not head.startswith(MAGIC):
        return None
    fields = dict(kv.split("=") for kv in head[len(MAGIC):].split(b"\n")[0].decode().split())
    return int(fields["size"]), int(fields["crc32"], 16)


def contents_seal(path):
    crc = 0
    with open(path, "rb") as f:
        f.seek(SEAL_BYTES)
        for block in iter(lambda: f.read(1 << 20), b""):
            crc = zlib.crc32(block, crc)
    return os.path.getsize(path) - SEAL_BYTES, crc


def damage(path, expected):
    """Why the file at path is not the sealed file expected (None when it is)."""
    if not os.path.exists(path):
        return "missing"
    recorded = seal_of(path)
    if expected is not None and recorded is not None and recorded != expected:
        return "not the file the master recorded"
    want = recorded if recorded is not None else expected
    if want is None:
        return None  # written before seals: nothing to check
    if os.path.getsize(path) != want[0] + SEAL_BYTES:
        return "truncated or extended"
    if contents_seal(path)[1] != want[1]:
        return "contents do not match the checksum"
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("out")
    a = ap.parse_args()
    if os.path.exists(a.out):
        sys.exit("salvage_prefix: %s exists; choose another output" % a.out)
    why = damage(a.run, None)
    if why is not None:
        sys.exit("salvage_prefix: %s: the master itself is damaged (%s); its segments in %s.seg are plain "
                 "HDF5 files" % (a.run, why, a.run))
    with h5py.File(a.run, "r") as m:
        ids = [int(i) for i in m["/_writer/segment"][:]]
        sizes = m["/_writer/seal_size"][:] if "/_writer/seal_size" in m else [-1] * len(ids)
        crcs = m["/_writer/seal_crc32"][:] if "/_writer/seal_crc32" in m else [-1] * len(ids)
        attrs = {k: m.attrs[k] for k in m.attrs}
        tables = [k for k in m.keys() if not k.startswith("_")]
    good = []
    first_bad = None
    for i, size, crc in zip(ids, sizes, crcs):
        path = os.path.join(a.run + ".seg", "%08d.h5" % i)
        why = damage(path, None if size < 0 else (int(size), int(crc)))
        if why is not None:
            first_bad = (path, why)
            break
        good.append(path)
    columns = {}  # table -> name -> list of arrays
    for path in good:
        with h5py.File(path, "r") as s:
            for t in tables:
                if t not in s:
                    continue
                for name, d in s[t].items():
                    columns.setdefault(t, {}).setdefault(name, []).append(d[:])
    with h5py.File(a.out, "w") as out:
        for k, v in attrs.items():
            out.attrs[k] = v
        out.attrs["salvaged_from"] = a.run
        for t, cols in columns.items():
            arrays = [n[:-len("_start")] for n in cols if n.endswith("_start")]
            for name, parts in cols.items():
                data = np.concatenate(parts) if parts else np.array([])
                if name.endswith("_start"):
                    data = data - data[0] if len(data) else data  # the prefix's arrays start at 0
                out.create_dataset("/%s/%s" % (t, name), data=data)
            rows = len(np.concatenate(cols[next(n for n in cols if n not in arrays)])) if cols else 0
            out.attrs["num_" + t] = rows
            print("%s: %d records" % (t, rows))
        for t in tables:
            if t not in columns:
                out.attrs["num_" + t] = 0
                print("%s: 0 records" % t)
    if first_bad:
        print("stopped at %s (%s); %d of %d segments recovered" % (first_bad[0], first_bad[1], len(good), len(ids)))
    else:
        print("every segment is intact (%d); the whole trajectory was copied" % len(ids))


if __name__ == "__main__":
    main()
