# SPDX-License-Identifier: MIT
"""Writes the seed corpus of fuzz_solve (fuzz/corpus/*.bin) in the input format documented in fuzz_solve.cpp.

Usage: python3 fuzz/make_corpus.py [output directory]
"""
import re
import struct
import sys
from pathlib import Path

# the mode bytes of a double field
NOMINAL = b"\x00"
# index into kSpecial of fuzz_solve.cpp
SPECIAL = {"nan": 0, "inf": 1, "-inf": 2, "0": 3, "-0": 4, "-1": 5, "1e300": 6, "-1e300": 7, "1e-300": 8,
           "denorm": 9, "max": 10, "min": 11, "1": 12, "2": 13, "0.5": 14, "3": 15, "5": 16, "2+": 17, "5+": 18,
           "1-": 19, "0.999": 20, "1e-12": 21, "1e12": 22, "1e-6": 23, "1e7": 24, "fold": 25, "0.32": 26,
           "-nan": 27, "-1-": 28, "-1+": 29}
# index into kSpecialInt of fuzz_solve.cpp (int fields): byte = 240 + index
SPECIAL_INT = {0: 0, -1: 1, 256: 4, 257: 5, 10000: 6, 100000: 8, 100001: 9, 1000: 10}

# control bits of one solve
USE_LOAD, RESET, SOLVE, DISTRIBUTION, FRESH = 1, 2, 4, 8, 16

ROOT = Path(__file__).resolve().parent.parent


def field_table(header, record):
    """The fields of FieldTable<record> in header (cpp/include/terrawheel), in order, as (name, kind), kind one of
    "enum", "int", "double": the byte layout fuzz_solve.cpp decodes (decode_record walks the same table)."""
    text = (ROOT / "cpp/include/terrawheel" / header).read_text()
    body = text[text.index(f"struct FieldTable<{record}> {{"):]
    body = body[:body.index("\n};")]
    aliases = dict(re.findall(r"using (\w+) = Field<\w+, (\w+)>;", body))
    fields = []
    for m in re.finditer(r'reading\("(\w+)"|Field<\w+, (\w+)>\{"(\w+)"|\b(\w+)\{"(\w+)"', body):
        if m.group(1):
            fields.append((m.group(1), "enum"))
        elif m.group(3):
            fields.append((m.group(3), m.group(2)))
        elif m.group(4) in aliases:
            fields.append((m.group(5), aliases[m.group(4)]))
    assert fields and all(kind in ("enum", "int", "double") for _, kind in fields), (record, fields)
    return fields


# the records in the order fuzz_solve.cpp decodes them
RECORDS = [("options", field_table("options.hpp", "ModelOptions")),
           ("numerics", field_table("options.hpp", "NumericalOptions")),
           ("wheel", field_table("parameters.hpp", "Wheel")),
           ("terrain", field_table("parameters.hpp", "Terrain"))]
READINGS = [name for name, kind in RECORDS[0][1] if kind == "enum"]


def raw(x):
    """A double field holding exactly x."""
    return b"\xf0" + struct.pack("<d", x)


def special(name):
    return bytes([192, SPECIAL[name]])


def integer(n):
    """An int field: 0 = default."""
    if n is None:
        return b"\x00"
    if 1 <= n < 240:
        return bytes([n])
    return bytes([240 + SPECIAL_INT[n]])


def value(v):
    if v is None:
        return NOMINAL
    if isinstance(v, str):
        return special(v)
    return raw(float(v))


def encode(fields, given):
    """One record: each field from `given` (by name), the nominal value where absent (enum 0, int and double: the
    fuzzer's nominal)."""
    unknown = set(given) - {name for name, _ in fields}
    assert not unknown, unknown
    out = b""
    for name, kind in fields:
        v = given.get(name)
        out += bytes([v or 0]) if kind == "enum" else integer(v) if kind == "int" else value(v)
    return out


def every_reading(index):
    """Every enumerated reading of ModelOptions at the same index."""
    return {name: index for name in READINGS}


def case(options=None, numerics=None, wheel=None, terrain=None, solves=((0, 0.1, None),)):
    """Each record a dict by field name (None or absent: the nominal value); solves: (control bits, slip, load)."""
    given = {"options": options, "numerics": numerics, "wheel": wheel, "terrain": terrain}
    out = b"".join(encode(fields, given[record] or {}) for record, fields in RECORDS)
    assert 1 <= len(solves) <= 6
    out += bytes([len(solves) - 1])
    for control, slip, load in solves:
        out += bytes([control]) + value(slip) + value(load)
    return out


SEEDS = {
    # the paper's case along its branch, through the fold (0.3148) and past it
    "paper_sweep": case(solves=[(SOLVE | DISTRIBUTION | FRESH, 0.0, None), (SOLVE, 0.1, None), (0, 0.2, None),
                                (DISTRIBUTION, 0.3, None), (SOLVE, 0.31, None), (SOLVE, 0.4, None)]),
    # straight to the fold region from the rest state (continuation), then a reset
    "paper_fold": case(solves=[(FRESH, 0.3148, None), (RESET | SOLVE, 0.32, None), (RESET, 0.25, None)]),
    # every alternative reading (index 1 of each enum), literal sum with 100 steps
    "options_alt": case(options={**every_reading(1), "slip_sinkage_steps": 100},
                        solves=[(SOLVE | FRESH, 0.05, None), (DISTRIBUTION, 0.15, None), (0, 0.25, None)]),
    # the third readings where there are three (MaxStress, None, Zero)
    "options_third": case(options={"switch_point": 2, "compaction_speed": 2, "resultant_angle": 2},
                          solves=[(DISTRIBUTION | FRESH, 0.1, None), (SOLVE, 0.2, None)]),
    "options_moment_balance": case(options={"compaction_speed": 1, "rut_plate": 1, "resultant_angle": 1,
                                             "corrected_entry": 1}, solves=[(FRESH, 0.1, None), (0, 0.3, None)]),
    # load changes between solves: heavy, tiny, absurd
    "loads": case(solves=[(USE_LOAD, 0.1, 1520.0), (USE_LOAD, 0.1, 3000.0), (USE_LOAD | SOLVE, 0.1, "1e7"),
                          (USE_LOAD, 0.1, "1e-6"), (USE_LOAD | SOLVE, 0.1, 800.0), (USE_LOAD, 0.1, "1")]),
    # the braked half: skid, the locked wheel (slip -1) and just above it, the braked side of 0
    "braking": case(solves=[(FRESH, -0.05, None), (SOLVE, -0.3, None), (0, "-1", None), (FRESH, "-1+", None),
                            (DISTRIBUTION, "-0", None)]),
    # invalid slips and loads: InvalidInput / invalid_argument
    "invalid_calls": case(solves=[(SOLVE, "nan", None), (SOLVE, "1", None), (SOLVE, "-1-", None),
                                  (SOLVE, "1-", None), (USE_LOAD | SOLVE, 0.1, "inf"), (USE_LOAD | SOLVE, 0.1, "-0")]),
    # invalid construction (the first invalid field is named)
    "invalid_n1": case(terrain={"n1": "2+"}),
    "invalid_load": case(wheel={"load": "nan"}),
    "invalid_steps": case(options={"slip_sinkage_steps": 0}),
    # extreme but valid values
    "huge_radius": case(wheel={"radius": "1e300"}, solves=[(SOLVE, 0.1, None)]),
    "huge_stiffness": case(terrain={"kc1": "1e300", "kphi1": "1e300"}, solves=[(SOLVE, 0.1, None)]),
    "soft_soil": case(terrain={"kc1": 1.0, "kphi1": 1.0}, solves=[(SOLVE, 0.1, None)]),
    "tiny_speed": case(wheel={"peripheral_speed": "1e-300"}, solves=[(0, 0.0, None), (0, 0.5, None)]),
    "exponents_max": case(terrain={"n1": "2", "n2": "2", "kappa": "3", "c1": "5", "c2": "5", "tan_phi": "5"},
                          solves=[(FRESH, 0.1, None), (0, 0.5, None)]),
    "cohesive": case(terrain={"ca": 5000.0, "lam": "0", "c0": "0"}, solves=[(DISTRIBUTION, 0.2, None)]),
    # coarse numerics: 2 nodes, 1 iteration, loose tolerance
    "coarse_numerics": case(numerics={"quadrature_nodes": 2, "max_iterations": 1, "tolerance": 1e-3},
                             solves=[(FRESH, 0.1, None), (0, 0.2, None)]),
    "fine_numerics": case(numerics={"quadrature_nodes": 256, "tolerance": 1e-15}, solves=[(0, 0.1, None)]),
    # out-of-range enum values (refused, naming the option)
    "enum_out_of_range": case(options={**every_reading(255), "switch_point": 0, "resultant_angle": 0},
                              solves=[(0, 0.1, None)]),
    # the work bound: 10 evaluations per solve
    "work_limit": case(numerics={"max_evaluations": 10}, solves=[(SOLVE | FRESH, 0.1, None), (0, 0.3, None)]),
    # a known rate-law range, and half of one (refused)
    "rate_speeds": case(terrain={"rate_speed_min": 0.001, "rate_speed_max": 0.2}, solves=[(SOLVE, 0.1, None)]),
    "rate_speed_half": case(terrain={"rate_speed_max": 0.2}),
    "empty": b"",
}


def main():
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent / "corpus"
    out.mkdir(parents=True, exist_ok=True)
    for name, data in SEEDS.items():
        (out / f"{name}.bin").write_bytes(data)
    print(f"{len(SEEDS)} seeds in {out}")


if __name__ == "__main__":
    main()
