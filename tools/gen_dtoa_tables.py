#!/usr/bin/env python3
"""Write server/dtoa_tables.h, the tables of server/dtoa.c.

    python3 tools/gen_dtoa_tables.py [OUTPUT]     (default: stdout)

Schubfach (Raffaello Giulietti, "The Schubfach way to render doubles",
2020), which dtoa.c uses for every normal double but the powers of two,
turns c * 2^q into a decimal with 64 x 128 bit multiplications by a power
of ten kept to 128 bits, rounded up:

  POW10[e - POW10_MIN] = floor(10^e * 2^(127 - floor(log2(10^e)))) + 1,
                         e = -k, k = floor(q log10(2)) the decimal exponent
                         taken out (in [2^127, 2^128)).

Ryu (Ulf Adams, PLDI 2018), kept for the powers of two (whose rounding
interval is narrower below), multiplies by a power of five kept to 125
bits:

  e2 >= 0: POW5_INV[q] = floor(2^(bits(5^q) - 1 + 125) / 5^q) + 1, q the
           decimal exponent taken out;
  e2 <  0: POW5[i] = the leading 125 bits of 5^i (truncated), i = -e2 - q.

The index ranges are those that dtoa.c's own expressions reach for every
finite double, computed here with the same integer formulas.  The script
also checks that those formulas (the cheap logarithms dtoa.c uses) are
exact over that range, so the C code may rely on them.  Python's integers
are unbounded, so every entry is exact.  The output depends on nothing but
this file: a test regenerates it and compares it with the committed header.
"""

import sys

MANTISSA_BITS = 52
BIAS = 1023
POW5_INV_BITS = 125
POW5_BITS = 125

# Schubfach: x = c * 2^q, c the 53-bit significand, q for exponent fields
# 1 .. 2046.
Q_MIN = 1 - BIAS - MANTISSA_BITS
Q_MAX = 2046 - BIAS - MANTISSA_BITS

# dtoa.c works on 4 * m2 (two extra bits for the interval bounds), hence -2.
E2_MIN = 1 - BIAS - MANTISSA_BITS - 2  # smallest binary exponent (field 0 or 1)
E2_MAX = 2046 - BIAS - MANTISSA_BITS - 2  # largest finite exponent field


# The integer approximations dtoa.c uses, written exactly as there.
def pow5bits(e):
    """Bit length of 5^e."""
    return ((e * 1217359) >> 19) + 1


def log10_pow2(e):
    """floor(log10(2^e))."""
    return (e * 78913) >> 18


def log10_pow5(e):
    """floor(log10(5^e))."""
    return (e * 732923) >> 20


def floor_log10_pow2(q):
    """floor(log10(2^q)) for q of either sign (>> floors, as C's arithmetic
    shift of a negative int does on gcc and clang)."""
    return (q * 315653) >> 20


def floor_log2_pow10(e):
    """floor(log2(10^e)) for e of either sign."""
    return (e * 1741647) >> 19


def exact_floor_log10_pow2(q):
    if q >= 0:
        return len(str(2**q)) - 1
    return -len(str(2**-q))  # 2^-q is no power of ten for q < 0


def exact_floor_log2_pow10(e):
    if e >= 0:
        return (10**e).bit_length() - 1
    return -(10**-e).bit_length()  # 10^-e is no power of two for e < 0


def schubfach_range():
    """The exponents e = -k of POW10 that dtoa.c's Schubfach reaches, with
    its logarithms checked exact on the way and its shift h in 1 .. 4 (so
    that 4 c << h, below 2^59, fits 64 bits)."""
    es = []
    for q in range(Q_MIN, Q_MAX + 1):
        k = floor_log10_pow2(q)
        assert k == exact_floor_log10_pow2(q), ("floor_log10_pow2", q)
        assert floor_log2_pow10(-k) == exact_floor_log2_pow10(-k), ("floor_log2_pow10", -k)
        h = q + floor_log2_pow10(-k) + 1
        assert 1 <= h <= 4, ("h", q, h)
        es.append(-k)
    return min(es), max(es)


def pow10_128(e):
    """floor(10^e * 2^(127 - floor(log2(10^e)))) + 1, exactly."""
    s = 127 - exact_floor_log2_pow10(e)
    num, den = (10**e, 1) if e >= 0 else (1, 10**-e)
    if s >= 0:
        num <<= s
    else:
        den <<= -s
    g = num // den + 1
    assert 1 << 127 < g < 1 << 128, ("pow10_128", e)
    return g


def check_approximations():
    for e in range(0, max(E2_MAX, -E2_MIN) + 1):
        assert pow5bits(e) == (5**e).bit_length(), ("pow5bits", e)
        assert log10_pow2(e) == len(str(2**e)) - 1, ("log10_pow2", e)
        assert log10_pow5(e) == len(str(5**e)) - 1, ("log10_pow5", e)


def index_ranges():
    """Largest q (e2 >= 0) and largest i (e2 < 0) that dtoa.c computes; on
    the way, checks that its shift j stays in (64, 128), which mul_shift
    assumes."""
    q_max = i_max = 0
    for e2 in range(0, E2_MAX + 1):
        q = log10_pow2(e2) - (e2 > 3)
        j = -e2 + q + POW5_INV_BITS + pow5bits(q) - 1
        assert 64 < j < 128, ("shift", e2, j)
        q_max = max(q_max, q)
    for e2 in range(E2_MIN, 0):
        q = log10_pow5(-e2) - (-e2 > 1)
        i = -e2 - q
        j = q - (pow5bits(i) - POW5_BITS)
        assert 64 < j < 128, ("shift", e2, j)
        i_max = max(i_max, i)
    return q_max, i_max


def pow5_inv(q):
    return (1 << (pow5bits(q) - 1 + POW5_INV_BITS)) // 5**q + 1


def pow5(i):
    p = 5**i
    shift = p.bit_length() - POW5_BITS
    return p >> shift if shift >= 0 else p << -shift


def rows(values):
    out = []
    for v in values:
        assert 0 < v < 1 << 128
        out.append("    {%20du, %20du}," % (v & (2**64 - 1), v >> 64))
    return "\n".join(out)


def render():
    check_approximations()
    q_max, i_max = index_ranges()
    inv = [pow5_inv(q) for q in range(q_max + 1)]
    pos = [pow5(i) for i in range(i_max + 1)]
    # 5^q lies in (2^(bits-1), 2^bits], so the quotient has 125 bits; for
    # q = 0 it is 2^125 + 1 (126 bits): still one 128-bit multiplier.
    assert all(v.bit_length() == POW5_INV_BITS for v in inv[1:])
    assert all(v.bit_length() == POW5_BITS for v in pos)
    e_min, e_max = schubfach_range()
    p10 = [pow10_128(e) for e in range(e_min, e_max + 1)]
    return """\
/*
 * dtoa_tables.h - powers of ten (Schubfach) and of five (Ryu) for
 * server/dtoa.c.
 * GENERATED by tools/gen_dtoa_tables.py; do not edit.  Regenerate with
 *     python3 tools/gen_dtoa_tables.py server/dtoa_tables.h
 * Each entry is {low 64 bits, high 64 bits} of one integer below 2^128.
 */
#ifndef COLIMPACT_DTOA_TABLES_H
#define COLIMPACT_DTOA_TABLES_H

#include <stdint.h>

#define DTOA_POW10_MIN %d
#define DTOA_POW10_SIZE %d

/* floor(10^e * 2^(127 - floor(log2(10^e)))) + 1 for e = %d .. %d, at
   [e - DTOA_POW10_MIN]: 10^e rounded up to 128 bits, top bit set. */
static const uint64_t DTOA_POW10[DTOA_POW10_SIZE][2] = {
%s
};

#define DTOA_POW5_INV_BITS %d
#define DTOA_POW5_BITS     %d
#define DTOA_POW5_INV_SIZE %d
#define DTOA_POW5_SIZE     %d

/* floor(2^(bits(5^q) - 1 + %d) / 5^q) + 1 for q = 0 .. %d. */
static const uint64_t DTOA_POW5_INV[DTOA_POW5_INV_SIZE][2] = {
%s
};

/* The leading %d bits of 5^i for i = 0 .. %d. */
static const uint64_t DTOA_POW5[DTOA_POW5_SIZE][2] = {
%s
};

#endif
""" % (e_min, len(p10), e_min, e_max, rows(p10), POW5_INV_BITS, POW5_BITS, len(inv), len(pos), POW5_INV_BITS, q_max, rows(inv),
       POW5_BITS, i_max, rows(pos))


def main(argv):
    text = render()
    if len(argv) > 1:
        with open(argv[1], "w", encoding="ascii") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
