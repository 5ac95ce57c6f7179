/*
 * dtoa.c - shortest round-trip decimal text of doubles (Schubfach, and Ryu
 * for the powers of two), in %g layout.  See dtoa.h.  The powers of ten
 * and five come from tools/gen_dtoa_tables.py.
 *
 * Schubfach in brief (Raffaello Giulietti, "The Schubfach way to render
 * doubles", 2020): x = c * 2^q reads back from every decimal inside (or,
 * c even, on the ends of) [x - 2^q / 2, x + 2^q / 2].  With
 * k = floor(log10(2^q)), s = floor(x / 10^k) has 16 or 17 digits and the
 * interval is 1 to 10 units of 10^k wide: it holds at most one multiple of
 * 10 (then the shortest: 10 floor(s / 10) or the next one), else s or
 * s + 1, the nearer to x if both.  x and the two ends, times 4 so that
 * the ends are integers too, are scaled by 10^-k with one 64 x 128 bit
 * product each, rounded to odd: the result is exact when even, and the
 * comparisons with the (even) candidates times 4 come out as with the
 * exact values.  At a power of two the interval below x is half as wide,
 * and 46 of them need their correctly rounded 17 digits (dtoa.h): those go
 * through Ryu, below.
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

/* The rare paths stay out of line: the common one then needs no stack
   frame (no registers saved and restored). */
#if defined(__GNUC__)
#define NOINLINE __attribute__((noinline))
#else
#define NOINLINE
#endif

#define MANT_BITS   52
#define EXP_BIAS    1023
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
    const uint64_t l = (uint64_t)lo;               /* m2 * mul = h 2^64 + l */
    const u128 h = (lo >> 64) + (u128)m2 * mul[1]; /* below 2^115 */
    const uint64_t l4 = l << 2;                    /* times 4 */
    const u128 h4 = (h << 2) | (l >> 62);
    const uint64_t add_l = mul[0] << 1; /* 2 mul */
    const u128 add_h = ((u128)mul[1] << 1) | (mul[0] >> 63);
    const uint64_t sub_l = mul[0] << mm_shift; /* (1 + mm_shift) mul */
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

/* d.digits != 0 without its trailing zeros: 8 at a time while possible
   (at most twice), then 4, 2 and 1 (at most 7 remain). */
static inline decimal strip_zeros(decimal d)
{
    while (d.digits % 100000000u == 0) {
        d.digits /= 100000000u;
        d.exp += 8;
    }
    if (d.digits % 10000u == 0) {
        d.digits /= 10000u;
        d.exp += 4;
    }
    if (d.digits % 100u == 0) {
        d.digits /= 100u;
        d.exp += 2;
    }
    if (d.digits % 10u == 0) {
        d.digits /= 10u;
        d.exp += 1;
    }
    return d;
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

/* Ryu's scaled interval (scale()): x, its upper and its lower end over
   10^e10, and whether the digits removed from vm and from vr are all zero
   so far. */
typedef struct {
    uint64_t vr, vp, vm;
    int vm_zeros, vr_zeros;
} ryu_interval;

/* The removed digits are all zero so far: known exactly only where the
   power of five is small; needed for an end that belongs to the interval
   (ends_in) and for exact halves.  x = mv * 2^e2, q as scale() gives it;
   an upper end found to be exact is moved inside (it does not belong). */
static inline void exact_ends(ryu_interval *iv, int e2, int q, uint64_t mv, uint64_t mm_shift,
                              int ends_in)
{
    if (e2 >= 0) {
        if (q <= 21) {
            /* 5^q can divide at most one of mv - 1 - mm_shift, mv, mv + 2. */
            if (mv % 5 == 0)
                iv->vr_zeros = multiple_of_pow5(mv, q);
            else if (ends_in)
                iv->vm_zeros = multiple_of_pow5(mv - 1 - mm_shift, q);
            else
                iv->vp -= (uint64_t)multiple_of_pow5(mv + 2, q); /* vp itself is outside */
        }
    } else {
        if (q <= 1) {
            /* mv has two trailing zero bits, mv + 2 one, mv - 1 - mm_shift
               one iff mm_shift. */
            iv->vr_zeros = 1;
            if (ends_in)
                iv->vm_zeros = mm_shift == 1;
            else
                iv->vp--;
        } else if (q < 63) {
            /* The exact product has q trailing decimal zeros iff mv has q
               trailing binary zeros (the fives are plenty: -e2 >= q). */
            iv->vr_zeros = multiple_of_pow2(mv, q);
        }
    }
}

/* Rare exact case (iv.vm_zeros or iv.vr_zeros): follow the removed digits
   one by one; exact halves round to even, a lower end that belongs may
   give a shorter decimal still. */
static inline decimal exact_digits(ryu_interval iv, int ends_in, int e10)
{
    uint64_t vr = iv.vr, vp = iv.vp, vm = iv.vm;
    int vm_zeros = iv.vm_zeros, vr_zeros = iv.vr_zeros, removed = 0;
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
    const uint64_t out = vr + (below || last >= 5);
    return strip_zeros((decimal){out, e10 + removed, below && last < 5});
}

/* Common case: only the most significant removed digit decides the
   rounding, so digits may go in blocks: 8 while possible, then 4, 2 and 1
   (whether n digits can go is monotone in n).  Short decimals such as 1.29
   lose 14 or more digits in four steps.  (Branch-free selection measured
   slower: more work than the mispredictions.) */
static inline decimal common_digits(ryu_interval iv, int e10)
{
    uint64_t vr = iv.vr, vp = iv.vp, vm = iv.vm;
    int removed = 0, up = 0;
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
    /* vr == vm: vr lies below the (excluded) lower end, take vr + 1.  No
       trailing zero then: out is in (vm, vp] and no multiple of 10 is (the
       last test above failed). */
    const uint64_t out = vr + (vr == vm || up);
    return (decimal){out, e10 + removed, vr == vm && !up};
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
    ryu_interval iv = {0, 0, 0, 0, 0};
    int q;
    const int e10 = scale(e2, mv >> 2, mm_shift, &iv.vr, &iv.vp, &iv.vm, &q);

    exact_ends(&iv, e2, q, mv, mm_shift, ends_in);
    if (iv.vm_zeros || iv.vr_zeros)
        return exact_digits(iv, ends_in, e10);
    return common_digits(iv, e10);
}

/* ---- Schubfach (every normal double but the powers of two) ---------------- */

/* Schubfach's common result: x = w 10^exp (w in [10^15, 10^17), 16 or 17
   digits) and its k significant digits (15 to 17, w's without the trailing
   zero it has when a shorter decimal was found). */
typedef struct {
    uint64_t w;
    int exp, k;
} fast_decimal;

/* floor(q log10(2)) and floor(e log2(10)) for either sign (arithmetic
   shift of a negative int, as gcc and clang do); exact over the range used
   (q in -1074 .. 971, e = -k in -292 .. 324: checked by the generator). */
static inline int floor_log10_pow2(int q)
{
    return (q * 315653) >> 20;
}

static inline int floor_log2_pow10(int e)
{
    return (e * 1741647) >> 19;
}

/* r / 2^64 rounded to odd, for r = floor(P / 2^64) of a product P: the
   floor, its lowest bit set when P / 2^128 had a fraction. */
static inline uint64_t to_odd(u128 r)
{
    return (uint64_t)(r >> 64) | ((uint64_t)r != 0);
}

/* g * 4 c 2^h / 2^128 and the same for 4 c -+ 2 (the interval's ends),
   each rounded to odd, into *vb, *vbl, *vbr.  g = {low, high} is 10^-k
   rounded up; its excess over the exact value adds less than
   2^59 > 4 c 2^h to products whose fractions are counted in units of
   2^-128, so an exact result stays exact (and Schubfach's proof bounds
   the inexact ones away from integers).  One 192-bit product P = g cp,
   cp = 4 c 2^h; the ends are P -+ g 2^(h+1), exactly. */
static inline void scaled_interval(const uint64_t g[2], uint64_t c, int h, uint64_t *vb,
                                   uint64_t *vbl, uint64_t *vbr)
{
    const uint64_t cp = c << (h + 2);
    const u128 lo = (u128)g[0] * cp;
    const u128 up = (u128)g[1] * cp + (uint64_t)(lo >> 64); /* P = up 2^64 + p0 */
    const uint64_t p0 = (uint64_t)lo;
    const int sh = h + 1;                                      /* 2 .. 5 */
    const uint64_t d0 = g[0] << sh;                            /* D = g 2^sh = */
    const u128 dup = ((u128)g[1] << sh) | (g[0] >> (64 - sh)); /* dup 2^64 + d0 */
    *vb = to_odd(up);
    *vbl = to_odd(up - dup - (p0 < d0));
    *vbr = to_odd(up + dup + (uint64_t)(p0 + d0 < p0));
}

/* The shortest decimal that reads back to x = c 2^q, c = 2^52 + mant, for
   a normal x that is no power of two (mant != 0) or the smallest normal
   (its interval is symmetric too): the nearest to x among several, exact
   halves to even.  Returns 1 when it has 15 to 17 digits (s or s + 1, or
   the multiple of 10 with one zero), in *fast; else 0 and the multiple of
   10 in *d, its zeros not all stripped. */
static inline int schubfach(uint64_t mant, int bexp, fast_decimal *fast, decimal *d)
{
    const uint64_t c = mant | (UINT64_C(1) << MANT_BITS);
    const int q = bexp - EXP_BIAS - MANT_BITS;
    const uint64_t odd = c & 1; /* c odd: the ends do not read back (half to even) */
    const int k = floor_log10_pow2(q);
    const int h = q + floor_log2_pow10(-k) + 1; /* 1 .. 4 */
    const uint64_t *g = DTOA_POW10[-k - DTOA_POW10_MIN];
    /* 4 x / 10^k and the interval's ends at 4 (x -+ 2^q / 2) / 10^k. */
    uint64_t vb, vbl, vbr;
    scaled_interval(g, c, h, &vb, &vbl, &vbr);
    vbl += odd;
    vbr -= odd;
    const uint64_t s = vb >> 2;
    /* vbl, vbr now are the smallest and largest 4 y (y integer) inside:
       an odd (inexact) end compares with the even 4 y as its exact value
       does; an exact end is in or out with c even or odd. */
    /* A multiple of 10 inside (at most one: the interval is less than 10
       wide): sp or sp + 1 times 10, with sp = floor(s / 10).  Else s or
       s + 1: the one inside, or (both in) the nearer, vb against the
       midpoint 4 s + 2, a tie to even.  Chosen without branches: which
       case it is varies from number to number, and a branch would often
       be mispredicted. */
    const uint64_t sp = s / 10, sp10 = sp * 10;
    const int upin = vbl <= sp10 << 2, wpin = (sp10 + 10) << 2 <= vbr;
    const int shorter = upin ^ wpin;
    const uint64_t mid = (s << 2) + 2;
    const int uin = vbl <= s << 2, win = (s + 1) << 2 <= vbr;
    const int nearer_up = (vb > mid) | ((vb == mid) & (int)(s & 1));
    const uint64_t up = (uint64_t)(win & ((uin ^ 1) | nearer_up));
    /* The value at s's scale: 16 or 17 digits, the last a 0 if shorter;
       selected by a mask (gcc makes a ternary a branch here). */
    const uint64_t m = 0 - (uint64_t)shorter;
    const uint64_t w = ((sp10 + 10 * (uint64_t)wpin) & m) | ((s + up) & ~m);
    if (((sp + (uint64_t)wpin) % 10 == 0) & shorter) { /* one rare branch */
        /* A multiple of 100 (s + 1 would be the multiple of 10 found
           first): more zeros to strip. */
        *d = (decimal){sp + (uint64_t)wpin, k + 1, 0};
        return 0;
    }
    *fast = (fast_decimal){w, k, 17 - (w < 10000000000000000u) - shorter};
    return 1;
}

/* 8 digits of v < 10^8, zero-padded, as the ASCII bytes of a 64-bit word in
   memory order (first digit in the lowest address).  Split in lanes, all
   lanes at once: the word first holds v in the low 32 bits, then two
   4-digit numbers in 32-bit lanes, then four 2-digit ones in 16-bit lanes,
   then the digits in bytes, the more significant part in the higher lane;
   each step takes the quotient q of every lane by one multiplication
   (109951163 / 2^40 is 1/10^4 for v < 10^8, 5243 / 2^19 is 1/100 for
   x < 10^4, 103 / 2^10 is 1/10 for x < 100) and adds q (2^L - D): q to the
   upper lane, the remainder left in the lower one.  A final byte swap puts
   the first digit first. */
static inline uint64_t digits8(uint32_t v)
{
    uint64_t x = v;
    x += ((x * 109951163u) >> 40) * ((UINT64_C(1) << 32) - 10000u);
    x += (((x * 5243u) >> 19) & UINT64_C(0x0000007F0000007F)) * ((1u << 16) - 100u);
    x += (((x * 103u) >> 10) & UINT64_C(0x000F000F000F000F)) * ((1u << 8) - 10u);
    x += UINT64_C(0x3030303030303030);
#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_BIG_ENDIAN__
    x = __builtin_bswap64(x);
#endif
    return x;
}

/* f as %.{P}g writes it, P = max(15, f.k): 0.000ddd and d.ddd to
   dddddd.ddd straight into place, the other forms by layout(); writes at
   most 25 bytes of buf. */
static int layout_long(fast_decimal f, int neg, char *buf);

/* ---- Ryu (the powers of two) ---------------------------------------------- */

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
static NOINLINE int layout(decimal d, int k, int neg, char *buf)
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

static int layout_long(fast_decimal fd, int neg, char *buf)
{
    const int long17 = fd.w >= 10000000000000000u;
    const int k = fd.k;
    const int x10 = fd.exp + 15 + long17; /* exponent of the first digit */
    char *p = buf + neg;

    buf[0] = '-';
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    if (x10 >= -4 && x10 <= 5) {
        /* v: the digits padded to 17 with zeros on the right (past the
           text's end, overwritten by the NUL or left as scratch).  They go
           to s, after the z = max(0, -x10) zeros of 0.000ddd or where
           d.ddd's digits would be without the point; then the text's first
           8 bytes, made from the first 8 digits in a register, overwrite
           the start: "0." and the zeros before the digits, or the
           n = x10 + 1 digits before the point, the point and the digits
           after it.  Both forms by the same code (which one varies from
           number to number: a branch would be mispredicted), no load of
           what was just stored. */
        const uint64_t v = long17 ? fd.w : fd.w * 10;
        const uint64_t q8 = v / 100000000u;
        const uint64_t first = (q8 * UINT64_C(1441151881)) >> 57; /* q8 / 10^8 for q8 < 10^9 */
        const uint64_t a = digits8((uint32_t)(q8 - first * 100000000u));
        const uint64_t b = digits8((uint32_t)(v - q8 * 100000000u));
        const uint64_t f = '0' + first;
        const int z = x10 < 0 ? -x10 : 0, n = x10 < 0 ? 1 : x10 + 1;
        char *s = p + 1 + z;
        s[0] = (char)f;
        memcpy(s + 1, &a, 8);
        memcpy(s + 9, &b, 8);
        const uint64_t dw = f | (a << 8);                          /* the first 8 digits */
        const uint64_t keep = (UINT64_C(1) << (8 * n)) - 1;        /* n bytes */
        const uint64_t zeros = (UINT64_C(1) << (8 * (1 + z))) - 1; /* 1 + z bytes */
        uint64_t point, lead;
        memcpy(&lead, "0.000000", 8);
        point = (dw & keep) | ((uint64_t)'.' << (8 * n)) | ((dw << 8) & ~((keep << 8) | 0xFF));
        lead = (lead & zeros) | (dw << (8 * (1 + z)));
        const uint64_t w = x10 < 0 ? lead : point;
        memcpy(p, &w, 8);
        p += 1 + z + k;
        *p = '\0';
        return (int)(p - buf);
    }
#endif
    const uint64_t unit = 16 + long17 - k ? 10u : 1u; /* the trailing zero when shorter */
    return layout((decimal){fd.w / unit, x10 - k + 1, 0}, k, neg, buf);
}

/* Every number but the normal ones that are no power of two: NaN, inf,
   zeros, subnormals, the powers of two (by Ryu). */
static NOINLINE int other_numbers(double x, char *buf)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    const int neg = (int)(bits >> 63);
    const int bexp = (int)(bits >> MANT_BITS) & EXP_SPECIAL;
    const uint64_t mant = bits & ((UINT64_C(1) << MANT_BITS) - 1);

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
           back, and %.15g printed the nearest, not the shortest. */
        return printf_path(x, buf);
    }
    decimal d = shortest(mant, bexp);
    const int k = digit_count(d.digits);
    /* Ryu's digits are the correctly rounded ones (what %.{k}g prints)
       unless raised.  That happens only at a power of two, whose interval
       is narrower below x: the shortest may have 16 digits above x while
       the correctly rounded 16 digits (below x) do not read back, and then
       %.17g was printed.  (46 powers of two; k <= 15 or 17 cannot differ,
       as one 15-digit decimal at most fits in the interval and the
       correctly rounded 17 always do.) */
    if (d.raised && k == 16) {
        d = pow2_digits17(bexp);
        return layout(d, digit_count(d.digits), neg, buf);
    }
    return layout(d, k, neg, buf);
}

int dtoa_shortest(double x, char *buf)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    const int bexp = (int)(bits >> MANT_BITS) & EXP_SPECIAL;
    const uint64_t mant = bits & ((UINT64_C(1) << MANT_BITS) - 1);
    decimal d;

    /* Normal (exponent field 1 .. 2046) and no power of two but the
       smallest normal, whose interval is symmetric too (the subnormals
       below have the same spacing): Schubfach. */
    if ((unsigned)(bexp - 1) >= EXP_SPECIAL - 1 || (mant == 0 && bexp > 1))
        return other_numbers(x, buf);
    const int neg = (int)(bits >> 63);
    fast_decimal f;
    if (schubfach(mant, bexp, &f, &d))
        return layout_long(f, neg, buf);
    d = strip_zeros(d);
    return layout(d, digit_count(d.digits), neg, buf);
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
