/*
 * dtoa.c - shortest round-trip decimal text of doubles (Ryu), in %g layout.
 * See dtoa.h.  The powers of five come from tools/gen_dtoa_tables.py.
 *
 * Ryu in brief: x = m2 * 2^e2 reads back from every decimal strictly inside
 * (or, m2 even, on the ends of) the interval [x - ulp/2, x + ulp/2].  Scale
 * x and both ends by 2^e2 / 10^e10 with one 64 x 128 bit multiplication by
 * a power of five (the tables), chosen so that the three scaled integers
 * vm < vr < vp keep about 17 digits; then drop decimal digits while the
 * interval still holds a number with fewer digits, and round vr to the
 * digits that remain.
 */
#include "dtoa.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dtoa_tables.h"

#ifndef __SIZEOF_INT128__
#error "dtoa.c needs unsigned __int128 (gcc or clang on a 64-bit target)"
#endif
__extension__ typedef unsigned __int128 u128;

#define MANT_BITS 52
#define EXP_BIAS  1023
#define EXP_SPECIAL 0x7ff /* exponent field of inf and NaN */

/* "00" .. "99" back to back: two digits per division. */
static const char PAIRS[201] = "00010203040506070809101112131415161718192021222324"
                               "25262728293031323334353637383940414243444546474849"
                               "50515253545556575859606162636465666768697071727374"
                               "75767778798081828384858687888990919293949596979899";

static const uint64_t POW10[20] = {1u,
                                   10u,
                                   100u,
                                   1000u,
                                   10000u,
                                   100000u,
                                   1000000u,
                                   10000000u,
                                   100000000u,
                                   1000000000u,
                                   10000000000u,
                                   100000000000u,
                                   1000000000000u,
                                   10000000000000u,
                                   100000000000000u,
                                   1000000000000000u,
                                   10000000000000000u,
                                   100000000000000000u,
                                   1000000000000000000u,
                                   10000000000000000000u};

/* Bit length of 5^e, floor(log10(2^e)), floor(log10(5^e)) by integer
   arithmetic; exact for 0 <= e <= 1076 (the generator checks that range,
   which covers every exponent used here). */
static inline int pow5_bits(int e)
{
    return (int)(((uint32_t)e * 1217359u) >> 19) + 1;
}

static inline int log10_pow2(int e)
{
    return (int)(((uint32_t)e * 78913u) >> 18);
}

static inline int log10_pow5(int e)
{
    return (int)(((uint32_t)e * 732923u) >> 20);
}

/* Bits [s, s + 64) of h, 0 < s < 64: two 64-bit shifts, not the branchy
   variable 128-bit one. */
static inline uint64_t shift_right(u128 h, int s)
{
    return ((uint64_t)h >> s) | ((uint64_t)(h >> 64) << (64 - s));
}

/* vr, vp, vm = bits [j, j + 64) of the 192-bit products mv * mul,
   (mv + 2) * mul and (mv - 1 - mm_shift) * mul, with mv = 4 m2 and mul a
   table entry {low, high} (below 2^126); 64 < j < 128 (118 .. 125 here,
   checked by the generator).  Two multiplications, for m2 * mul: the three
   products are 4 times it plus or minus a small multiple of mul. */
static inline void mul_shift_all(uint64_t m2, const uint64_t mul[2], int j, uint64_t mm_shift,
                                 uint64_t *vr, uint64_t *vp, uint64_t *vm)
{
    const u128 lo = (u128)m2 * mul[0];
    const uint64_t l = (uint64_t)lo;                     /* m2 * mul = h 2^64 + l */
    const u128 h = (lo >> 64) + (u128)m2 * mul[1];       /* below 2^115 */
    const uint64_t l4 = l << 2;                          /* times 4 */
    const u128 h4 = (h << 2) | (l >> 62);
    const uint64_t add_l = mul[0] << 1;                  /* 2 mul */
    const u128 add_h = ((u128)mul[1] << 1) | (mul[0] >> 63);
    const uint64_t sub_l = mul[0] << mm_shift;           /* (1 + mm_shift) mul */
    const u128 sub_h = ((u128)mul[1] << mm_shift) | ((mul[0] >> 63) & mm_shift);
    const uint64_t lp = l4 + add_l;
    const int s = j - 64;
    *vr = shift_right(h4, s);
    *vp = shift_right(h4 + add_h + (lp < l4), s);
    *vm = shift_right(h4 - sub_h - (l4 < sub_l), s);
}

/* v != 0 divisible by 5^p? */
static inline int multiple_of_pow5(uint64_t v, int p)
{
    int n = 0;
    while (v % 5 == 0) {
        v /= 5;
        n++;
    }
    return n >= p;
}

/* v divisible by 2^p (p < 64)? */
static inline int multiple_of_pow2(uint64_t v, int p)
{
    return (v & ((UINT64_C(1) << p) - 1)) == 0;
}

/* Decimal digits of v >= 1 (v < 2^64). */
static inline int digit_count(uint64_t v)
{
    int t = ((64 - __builtin_clzll(v)) * 1233) >> 12; /* floor or ceil of log10 */
    return t + (v >= POW10[t]);
}

/* The n decimal digits of v into dst (no NUL), right to left in pairs;
   eight at a time by 32-bit arithmetic once one 64-bit division has split
   them off (cheaper than 64-bit divisions all the way). */
static inline void put_digits(char *dst, uint64_t v, int n)
{
    char *p = dst + n;
    while (v >= 100000000u) {
        uint64_t q = v / 100000000u;
        uint32_t lo = (uint32_t)(v - q * 100000000u);
        uint32_t c = lo % 10000u, d = lo / 10000u;
        memcpy(p - 2, PAIRS + 2 * (c % 100u), 2);
        memcpy(p - 4, PAIRS + 2 * (c / 100u), 2);
        memcpy(p - 6, PAIRS + 2 * (d % 100u), 2);
        memcpy(p - 8, PAIRS + 2 * (d / 100u), 2);
        p -= 8;
        v = q;
    }
    uint32_t w = (uint32_t)v;
    while (w >= 10000u) {
        uint32_t c = w % 10000u;
        w /= 10000u;
        memcpy(p - 2, PAIRS + 2 * (c % 100u), 2);
        memcpy(p - 4, PAIRS + 2 * (c / 100u), 2);
        p -= 4;
    }
    if (w >= 100u) {
        memcpy(p - 2, PAIRS + 2 * (w % 100u), 2);
        w /= 100u;
        p -= 2;
    }
    if (w >= 10u)
        memcpy(p - 2, PAIRS + 2 * w, 2);
    else
        p[-1] = (char)('0' + w);
}

/* value = digits * 10^exp, digits without trailing zeros.  raised: the
   last digit was rounded up only because the correctly rounded one lies
   outside the rounding interval (see dtoa_shortest). */
typedef struct {
    uint64_t digits;
    int exp;
    int raised;
} decimal;

static inline decimal strip_zeros(decimal d)
{
    while (d.digits % 10 == 0) {
        d.digits /= 10;
        d.exp++;
    }
    return d;
}

/* An integer x in [1, 2^53): its digits are the shortest decimal (the
   interval is at most 1 wide, so no other integer reads back).  Returns 0
   if x is not such an integer. */
static int small_integer(uint64_t mant, int bexp, decimal *d)
{
    /* x = m2 * 2^-sh; sh wraps to a large value when x >= 2^53. */
    const unsigned sh = (unsigned)(EXP_BIAS + MANT_BITS - bexp);
    const uint64_t m2 = mant | (UINT64_C(1) << MANT_BITS);
    if (sh > MANT_BITS || (m2 & ((UINT64_C(1) << sh) - 1)) != 0)
        return 0;
    d->digits = m2 >> sh;
    d->exp = 0;
    d->raised = 0;
    return 1;
}

/* Ryu's step 3: x = mv * 2^e2 (mv = 4 m2) and its interval's ends,
   (mv + 2) 2^e2 and (mv - 1 - mm_shift) 2^e2, divided by 10^e10 and
   truncated, into vr, vp, vm; returns e10, and Ryu's q in *q (e10 for
   e2 >= 0, e10 - e2 below), which the exactness tests need.  10^e10 is
   chosen a power of ten below the bare digits: 17 to 19 digits remain. */
static inline int scale(int e2, uint64_t m2, uint64_t mm_shift, uint64_t *vr, uint64_t *vp,
                        uint64_t *vm, int *q)
{
    if (e2 >= 0) {
        /* x / 10^q = mv * 2^(e2 - q) / 5^q: by the table's 2^k / 5^q. */
        *q = log10_pow2(e2) - (e2 > 3);
        const int j = -e2 + *q + DTOA_POW5_INV_BITS + pow5_bits(*q) - 1;
        mul_shift_all(m2, DTOA_POW5_INV[*q], j, mm_shift, vr, vp, vm);
        return *q;
    }
    /* x / 10^e10 = mv * 5^i / 2^q with e10 = q + e2, i = -e2 - q: by the
       table's 5^i. */
    *q = log10_pow5(-e2) - (-e2 > 1);
    const int i = -e2 - *q;
    const int j = *q - (pow5_bits(i) - DTOA_POW5_BITS);
    mul_shift_all(m2, DTOA_POW5[i], j, mm_shift, vr, vp, vm);
    return *q + e2;
}

/* Ryu for a normal double (exponent field 1 .. 2046): the shortest decimal
   that reads back to x, and among several the one nearest to x (exact
   halves to even). */
static decimal shortest(uint64_t mant, int bexp)
{
    /* x = mv * 2^e2 with mv = 4 m2: two spare bits so that the interval's
       ends, half an ulp away, are integers too. */
    const int e2 = bexp - EXP_BIAS - MANT_BITS - 2;
    const uint64_t mv = 4 * (mant | (UINT64_C(1) << MANT_BITS));
    /* Round-half-even reading: an even mantissa owns its interval's ends. */
    const int ends_in = (mant & 1) == 0;
    /* At a power of two the ulp below is half the ulp above, so the lower
       end is a quarter ulp away (not at the smallest normal: the
       subnormals below have the same spacing). */
    const uint64_t mm_shift = mant != 0 || bexp <= 1;
    uint64_t vr, vp, vm;
    int q;
    const int e10 = scale(e2, mv >> 2, mm_shift, &vr, &vp, &vm, &q);
    /* The digits removed from vm (vr) are all zero so far: known exactly
       only where the power of five is small; needed for an end that belongs
       to the interval and for exact halves. */
    int vm_zeros = 0, vr_zeros = 0;

    if (e2 >= 0) {
        if (q <= 21) {
            /* 5^q can divide at most one of mv - 1 - mm_shift, mv, mv + 2. */
            if (mv % 5 == 0)
                vr_zeros = multiple_of_pow5(mv, q);
            else if (ends_in)
                vm_zeros = multiple_of_pow5(mv - 1 - mm_shift, q);
            else
                vp -= (uint64_t)multiple_of_pow5(mv + 2, q); /* vp itself is outside */
        }
    } else {
        if (q <= 1) {
            /* mv has two trailing zero bits, mv + 2 one, mv - 1 - mm_shift
               one iff mm_shift. */
            vr_zeros = 1;
            if (ends_in)
                vm_zeros = mm_shift == 1;
            else
                vp--;
        } else if (q < 63) {
            /* The exact product has q trailing decimal zeros iff mv has q
               trailing binary zeros (the fives are plenty: -e2 >= q). */
            vr_zeros = multiple_of_pow2(mv, q);
        }
    }

    int removed = 0;
    uint64_t out;
    if (vm_zeros || vr_zeros) {
        /* Rare exact case: follow the removed digits one by one. */
        unsigned last = 0; /* the last digit removed from vr */
        while (vp / 10 > vm / 10) {
            vm_zeros &= vm % 10 == 0;
            vr_zeros &= last == 0;
            last = (unsigned)(vr % 10);
            vr /= 10;
            vp /= 10;
            vm /= 10;
            removed++;
        }
        if (vm_zeros) {
            /* The lower end itself belongs: it may be shorter still. */
            while (vm % 10 == 0) {
                vr_zeros &= last == 0;
                last = (unsigned)(vr % 10);
                vr /= 10;
                vp /= 10;
                vm /= 10;
                removed++;
            }
        }
        if (vr_zeros && last == 5 && vr % 2 == 0)
            last = 4; /* exactly half: round to even */
        const int below = vr == vm && (!ends_in || !vm_zeros);
        out = vr + (below || last >= 5);
        return strip_zeros((decimal){out, e10 + removed, below && last < 5});
    } else {
        /* Common case: only the most significant removed digit decides the
           rounding, so digits may go in blocks: 8 while possible, then 4, 2
           and 1 (whether n digits can go is monotone in n).  Short decimals
           such as 1.29 lose 14 or more digits in four steps.  (Branch-free
           selection measured slower: more work than the mispredictions.) */
        int up = 0;
        while (vp / 100000000u > vm / 100000000u) {
            up = vr % 100000000u >= 50000000u;
            vr /= 100000000u;
            vp /= 100000000u;
            vm /= 100000000u;
            removed += 8;
        }
        if (vp / 10000u > vm / 10000u) {
            up = vr % 10000u >= 5000u;
            vr /= 10000u;
            vp /= 10000u;
            vm /= 10000u;
            removed += 4;
        }
        if (vp / 100u > vm / 100u) {
            up = vr % 100u >= 50u;
            vr /= 100u;
            vp /= 100u;
            vm /= 100u;
            removed += 2;
        }
        if (vp / 10u > vm / 10u) {
            up = vr % 10u >= 5u;
            vr /= 10u;
            vp /= 10u;
            vm /= 10u;
            removed += 1;
        }
        /* vr == vm: vr lies below the (excluded) lower end, take vr + 1.
           No trailing zero then: out is in (vm, vp] and no multiple of 10
           is (the last test above failed). */
        out = vr + (vr == vm || up);
        return (decimal){out, e10 + removed, vr == vm && !up};
    }
}

/* What %.17g prints for a power of two x = 2^(e2 + 54) (exponent field
   above 1): its correctly rounded 17 digits.  Ryu's vr = floor(x / 10^e10)
   has 18 or 19 digits when e10 was taken a power of ten lower (then
   x / 10^e10 >= 10 * 2^54), and is x or 10 x, exact, when not; dropping
   the digits past 17 rounds half up.  No exact half: that would need the
   decimal expansion of x to end at its 18th digit with a 5, which among
   the powers of two only 2^-25 does, and its shortest has 17 digits. */
static decimal pow2_digits17(int bexp)
{
    const int e2 = bexp - EXP_BIAS - MANT_BITS - 2;
    uint64_t vr, vp, vm;
    int q, removed = 0;
    const int e10 = scale(e2, UINT64_C(1) << MANT_BITS, 0, &vr, &vp, &vm, &q);
    const int extra = digit_count(vr) - 17; /* 0, 1 or 2 */
    if (extra > 0) {
        const uint64_t unit = POW10[extra], r = vr / unit;
        vr = r + (vr - r * unit >= unit / 2);
        removed = extra;
    }
    return strip_zeros((decimal){vr, e10 + removed, 0});
}

/* The old snprintf code, kept for the subnormal numbers (see
   dtoa_shortest). */
static int printf_path(double x, char *buf)
{
    int len = 0;
    for (int prec = 15; prec <= 17; prec++) {
        len = snprintf(buf, DTOA_BUF, "%.*g", prec, x);
        if (strtod(buf, NULL) == x)
            break;
    }
    return len;
}

/* d with k digits as %.{P}g writes it, P = max(15, k), into buf (at
   least DTOA_BUF bytes: the fixed-size copies below may write scratch bytes
   past the text, never past 25 bytes).  The digits go straight to their
   place; the few bytes before the point are moved afterwards. */
static int layout(decimal d, int k, int neg, char *buf)
{
    const int x10 = d.exp + k - 1; /* exponent of the first digit */
    const int prec = k > 15 ? k : 15;
    char *p = buf + neg;

    buf[0] = '-';
    if (x10 < -4 || x10 >= prec) { /* d.ddde+XX */
        int e = x10 < 0 ? -x10 : x10;
        put_digits(p + 1, d.digits, k);
        p[0] = p[1];
        p[1] = '.';
        p += k == 1 ? 1 : k + 1;
        p[0] = 'e';
        p[1] = x10 < 0 ? '-' : '+';
        p += 2;
        if (e >= 100) {
            *p++ = (char)('0' + e / 100);
            e %= 100;
        }
        memcpy(p, PAIRS + 2 * e, 2);
        p += 2;
    } else if (x10 < 0) { /* 0.000ddd */
        memcpy(p, "0.0000", 6);
        p += 1 - x10;
        put_digits(p, d.digits, k);
        p += k;
    } else if (k <= x10 + 1) { /* ddd000 */
        put_digits(p, d.digits, k);
        p += k;
        for (int z = 0; z < x10 + 1 - k; z += 8)
            memcpy(p + z, "00000000", 8);
        p += x10 + 1 - k;
    } else { /* ddd.ddd */
        put_digits(p + 1, d.digits, k);
        for (int i = 0; i <= x10; i++)
            p[i] = p[i + 1];
        p[x10 + 1] = '.';
        p += k + 1;
    }
    *p = '\0';
    return (int)(p - buf);
}

int dtoa_shortest(double x, char *buf)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    const int neg = (int)(bits >> 63);
    const int bexp = (int)(bits >> MANT_BITS) & EXP_SPECIAL;
    const uint64_t mant = bits & ((UINT64_C(1) << MANT_BITS) - 1);
    decimal d;

    if (bexp == EXP_SPECIAL) {
        memcpy(buf, "null", 5);
        return 4;
    }
    if (bexp == 0) {
        if (mant == 0) {
            memcpy(buf, "0", 2);
            return 1;
        }
        /* Subnormal: the ulp is so wide that several 15-digit decimals read
           back, and %.15g printed the nearest, not Ryu's shortest. */
        return printf_path(x, buf);
    }
    if (small_integer(mant, bexp, &d))
        d = strip_zeros(d);
    else
        d = shortest(mant, bexp);
    const int k = digit_count(d.digits);
    /* Ryu's digits are the correctly rounded ones (what %.{k}g prints)
       unless raised.  That happens only at a power of two, whose interval
       is narrower below x: the shortest may have 16 digits above x while
       the correctly rounded 16 digits (below x) do not read back, and then
       %.17g was printed.  (46 powers of two; k <= 15 or 17 cannot differ,
       as one 15-digit decimal at most fits in the interval and the
       correctly rounded 17 always do.) */
    if (d.raised && k == 16 && mant == 0 && bexp > 1) {
        d = pow2_digits17(bexp);
        return layout(d, digit_count(d.digits), neg, buf);
    }
    return layout(d, k, neg, buf);
}

int dtoa_long(long x, char *buf)
{
    /* The magnitude as unsigned: -LONG_MIN does not fit a long. */
    uint64_t u = x < 0 ? 0u - (uint64_t)x : (uint64_t)x;
    char *p = buf;
    int n = u ? digit_count(u) : 1;
    if (x < 0)
        *p++ = '-';
    put_digits(p, u, n);
    p[n] = '\0';
    return (int)(p - buf) + n;
}
