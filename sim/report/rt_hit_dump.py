#!/usr/bin/env python3
"""Reader of rtsim's hit dumps (rtsim --dump-hits FILE; docs/reports.md, "Hit dumps").

The same layout as sim/report/rt_hit_dump.h, in the Python standard library
only. As a module:

    import rt_hit_dump
    header, records = rt_hit_dump.read("hits.rthd")
    for r in records:
        print(r["kind"], r["org"], r["dir"], r["t"], r["prim"])

As a command:

    rt_hit_dump.py FILE              a summary: header, records per kind, hits
    rt_hit_dump.py --csv FILE        every record as a CSV line (floats as
                                     their binary32 bit patterns in hex)

Exit status 0, or 1 with one line on stderr for a file that is not a hit
dump of this version (a truncated last record is reported, and the whole
records before it are read).
"""
import struct
import sys

MAGIC = 0x44485452          # "RTHD"
VERSION = 1
HEADER_BYTES = 128
RECORD_BYTES = 96
KINDS = ("camera", "extend", "shadow")
# The hit record's flags word (firmware/hal/rt_regs.h's RT_HIT_FLAG_*; suite
# codes checks these against rtl_model/rtl/rt_pkg.sv): the hit bit, the status
HIT_FLAG_HIT = 0
HIT_FLAG_STATUS = 8
HIT_FLAG_STATUS_BITS = 4

HEADER_FIELDS = ("magic", "version", "header_bytes", "record_bytes", "kinds", "tri_count",
                 "width", "height", "spp", "seed", "engine", "arity", "bins", "leaf_max",
                 "scheme", "short_k", "stack_onchip", "stack_capacity", "max_visits", "exec",
                 "packet_w", "box_lanes", "tri_lanes", "wavefront")
# bytes 0..43: org, dir, tmin, tmax, t, u, v (binary32); 44..95: 13 words
RECORD_FORMAT = "<11f13I"
RECORD_WORDS = ("prim", "flags", "nodes", "leaves", "tri_tests", "cycles", "kind", "pass",
                "bounce", "pixel", "launch", "ray", "any_hit")


class DumpError(Exception):
    pass


def parse_header(data):
    if len(data) < HEADER_BYTES:
        raise DumpError("truncated (a partial header or record)")
    words = struct.unpack_from("<%dI" % len(HEADER_FIELDS), data, 0)
    h = dict(zip(HEADER_FIELDS, words))
    if h["magic"] != MAGIC:
        raise DumpError("not a hit dump (no RTHD magic)")
    if h["version"] != VERSION:
        raise DumpError("a hit dump of another version (%d, this reader reads %d)" % (h["version"], VERSION))
    if h["header_bytes"] != HEADER_BYTES or h["record_bytes"] != RECORD_BYTES:
        raise DumpError("header or record size does not match the version")
    return h


def parse_record(data, offset):
    """One record; floats as Python floats and as bit patterns (key + '_bits')."""
    f = struct.unpack_from("<11f", data, offset)
    fb = struct.unpack_from("<11I", data, offset)
    w = struct.unpack_from("<13I", data, offset + 44)
    r = dict(zip(RECORD_WORDS, w))
    r["org"], r["dir"] = f[0:3], f[3:6]
    r["org_bits"], r["dir_bits"] = fb[0:3], fb[3:6]
    for k, name in enumerate(("tmin", "tmax", "t", "u", "v")):
        r[name] = f[6 + k]
        r[name + "_bits"] = fb[6 + k]
    r["hit"] = r["flags"] >> HIT_FLAG_HIT & 1
    r["status"] = r["flags"] >> HIT_FLAG_STATUS & ((1 << HIT_FLAG_STATUS_BITS) - 1)
    return r


def read(path):
    """(header, records, trailing): trailing is the byte count of a partial last record."""
    with open(path, "rb") as fh:
        data = fh.read()
    h = parse_header(data)
    body = len(data) - HEADER_BYTES
    count, trailing = divmod(body, RECORD_BYTES)
    records = [parse_record(data, HEADER_BYTES + i * RECORD_BYTES) for i in range(count)]
    return h, records, trailing


def csv_line(r):
    bits = list(r["org_bits"]) + list(r["dir_bits"]) + [r[k + "_bits"] for k in ("tmin", "tmax", "t", "u", "v")]
    kind = KINDS[r["kind"]] if r["kind"] < len(KINDS) else "(null)"
    words = [r["prim"], r["flags"], r["nodes"], r["leaves"], r["tri_tests"], r["cycles"], kind,
             r["pass"], r["bounce"], r["pixel"], r["launch"], r["ray"], r["any_hit"]]
    return ",".join("%08x" % b for b in bits) + "," + ",".join(str(x) for x in words)


def main(argv):
    args = argv[1:]
    as_csv = bool(args) and args[0] == "--csv"
    if as_csv:
        args = args[1:]
    if len(args) != 1:
        sys.stderr.write("usage: rt_hit_dump.py [--csv] FILE\n")
        return 2
    path = args[0]
    try:
        h, records, trailing = read(path)
    except (OSError, DumpError) as e:
        sys.stderr.write("rt_hit_dump.py: %s: %s\n" % (path, e.strerror if isinstance(e, OSError) else e))
        return 1
    if trailing:
        sys.stderr.write("rt_hit_dump.py: %s: truncated (a partial last record of %d bytes, %d whole "
                         "records read)\n" % (path, trailing, len(records)))
    if as_csv:
        out = ["version %d kinds %d triangles %d %dx%d spp %d" %
               (h["version"], h["kinds"], h["tri_count"], h["width"], h["height"], h["spp"])]
        out += [csv_line(r) for r in records]
        sys.stdout.write("\n".join(out) + "\n")
    else:
        kinds = [KINDS[k] for k in range(len(KINDS)) if h["kinds"] >> k & 1]
        print("%s: version %d, %d triangles, %dx%d, %d spp, kinds %s" %
              (path, h["version"], h["tri_count"], h["width"], h["height"], h["spp"], ",".join(kinds)))
        for k, name in enumerate(KINDS):
            rs = [r for r in records if r["kind"] == k]
            if rs:
                hits = sum(r["hit"] for r in rs)
                print("  %-7s %8d rays, %8d hits, %.2f nodes/ray" %
                      (name, len(rs), hits, sum(r["nodes"] for r in rs) / len(rs)))
    return 1 if trailing else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
