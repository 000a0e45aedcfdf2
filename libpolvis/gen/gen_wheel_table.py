#!/usr/bin/env python3
"""Generates libpolvis/polvis_wheel_table.c from spec/wheel-cet-cbc1.csv (spec 1.2, 21.3, 21.4 and Appendix F).

    python3 libpolvis/gen/gen_wheel_table.py > libpolvis/polvis_wheel_table.c

The library needs only the linear values lin(v) of (21.4) of every entry of both wheels: of the 768 values
of the table T of the `cyclic` wheel (the CSV's decimal text, correctly rounded by float()) and of
code / 255 for the 256 codes of the `hsv` wheel. They are written as exact hexadecimal literals of what
this Python's math.pow (the C library's pow) gives; the unit test test_wheel.c reads the CSV itself and
checks each one against the C library's pow at run time, bit for bit.
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
CSV = os.path.join(HERE, "..", "..", "spec", "wheel-cet-cbc1.csv")

rows = [l.strip().split(",") for l in open(CSV) if l.strip() and not l.startswith("#")]
assert rows[0] == ["index", "R", "G", "B"]
rows = rows[1:]
assert len(rows) == 256 and [int(r[0]) for r in rows] == list(range(256))


def lin(v):
    """(21.4), in binary64 with the operations of the spec."""
    return v / 12.92 if v <= 0.04045 else math.pow((v + 0.055) / 1.055, 2.4)


cbc1_lin = "\n".join("    { %s, %s, %s },  /* %d */" % (tuple(lin(float(c)).hex() for c in r[1:4]) + (int(r[0]),))
                     for r in rows)
hsv_lin = "\n".join("    %s,  /* %d */" % (lin(code / 255.0).hex(), code) for code in range(256))
print('''/* polvis_wheel_table.c - the colours of the AoLP wheels (spec 1.2, 21.3, 21.4 and Appendix F) in linear
 * light: lin(v) of (21.4) of every entry of the table T of the `cyclic` wheel (CET-CBC1, Peter Kovesi's
 * colour-blind-safe cyclic map, colorcet's cyclic_protanopic_deuteranopic_bwyk_16_96_c31, CC-BY 4.0;
 * spec/wheel-cet-cbc1.csv) and of code / 255 for the codes of the `hsv` wheel, so that shading a wheel
 * pixel calls no pow.
 *
 * Generated from spec/wheel-cet-cbc1.csv by libpolvis/gen/gen_wheel_table.py; do not edit by hand.
 *
 * SPDX-License-Identifier: MIT
 */
#include "polvis_internal.h"

/* lin (21.4) of each value of T (entry i: R, G, B). */
const double polvis__wheel_cbc1_lin[256][3] = {
%s
};

/* lin (21.4) of code / 255 (one binary64 division), for the codes 0..255 of the hsv wheel (21.2). */
const double polvis__wheel_hsv_lin[256] = {
%s
};''' % (cbc1_lin, hsv_lin))
