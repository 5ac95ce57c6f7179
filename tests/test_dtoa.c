/*
 * test_dtoa.c - server/dtoa: dtoa_shortest() byte for byte against the
 * snprintf/strtod code it replaced (kept below as the oracle), strtod round
 * trips, the digit count against a brute-force search for the shortest,
 * dtoa_long() against %ld.
 *
 * Sample counts: COLIMPACT_DTOA_SAMPLES random 64-bit patterns (default
 * 10^7, split over RANDOM_PARTS tests so that Criterion runs them in
 * parallel) for the round trip and the identity, a tenth of it (10^6) for
 * the shortest-ness; set it lower for a quick run.  The time goes to the
 * oracle (up to three snprintf and strtod per number, about 2.5 us for
 * random patterns), glibc code that the sanitizer build does not
 * instrument: `make sanitize` keeps the full count.  The edges
 * (subnormals, powers of two and ten, integers...) are always checked in
 * full.  Failures are counted and the first few printed: a Criterion
 * assertion per number would cost more than the number.
 */
#include <criterion/criterion.h>

#include <float.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dtoa.h"
#include "dtoa_oracle.h"

#define RANDOM_PARTS   8
#define SHORTEST_PARTS 2
#define SEED           UINT64_C(0x636f6c696d706163) /* "colimpac" */

/* ---- helpers ---------------------------------------------------------------- */

/* splitmix64: its state only advances by the constant, so part p of a run
   starts at SEED + p * per_part * GAMMA, the same numbers as one long run. */
#define GAMMA UINT64_C(0x9E3779B97F4A7C15)

static uint64_t splitmix(uint64_t *s)
{
    uint64_t z = (*s += GAMMA);
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

static double from_bits(uint64_t u)
{
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

static uint64_t to_bits(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

static long samples(void)
{
    const char *s = getenv("COLIMPACT_DTOA_SAMPLES");
    long n = s ? strtol(s, NULL, 10) : 0;
    return n > 0 ? n : 10000000L;
}

/* Failures seen by this test process, and how many were printed. */
static long failures;

static void fail(const char *what, double x, const char *got, const char *want)
{
    if (failures++ < 10)
        cr_log_error("%s: x = %a (%.17g): got \"%s\", want \"%s\"", what, x, x, got, want);
}

/* dtoa_shortest(x) is the old text, NUL-terminated, its length returned,
   inside DTOA_BUF; and it reads back to x exactly (+0 for both zeros). */
static void check(double x)
{
    char got[DTOA_BUF + 8], want[DTOA_BUF];
    memset(got, 'X', sizeof got);
    int n = dtoa_shortest(x, got);
    old_format(x, want);
    if (n < 1 || n >= DTOA_BUF || got[n] != '\0' || (int)strlen(got) != n) {
        got[DTOA_BUF - 1] = '\0';
        fail("length", x, got, want);
        return;
    }
    if (strcmp(got, want) != 0)
        fail("not the old text", x, got, want);
    if (isfinite(x)) {
        char *end;
        double back = strtod(got, &end);
        if (*end != '\0' || to_bits(back) != to_bits(x == 0 ? 0.0 : x))
            fail("does not read back", x, got, "a round trip");
    } else if (strcmp(got, "null") != 0) {
        fail("non-finite", x, got, "null");
    }
}

static void check_both_signs(double x)
{
    check(x);
    check(-x);
}

static void expect_no_failures(long checked)
{
    cr_expect_eq(failures, 0, "%ld of %ld numbers wrong (first ones above)", failures, checked);
}

/* Significant digits of a number's text: those of the part before 'e',
   without leading zeros and (as %g drops them, or they are placeholders
   of an integer) trailing zeros. */
static int significant_digits(const char *s)
{
    char d[40];
    int n = 0;
    for (; *s && *s != 'e'; s++)
        if (*s >= '0' && *s <= '9' && (n > 0 || *s != '0') && n < (int)sizeof d)
            d[n++] = *s;
    while (n > 0 && d[n - 1] == '0')
        n--;
    return n;
}

/* Fewest digits p whose correctly rounded %.{p-1}e reads back, by binary
   search (valid where the rounding interval is symmetric: the correctly
   rounded value at more digits is never farther from x). */
static int brute_shortest(double x)
{
    char s[48];
    int lo = 1, hi = 17; /* 17 digits always read back */
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        snprintf(s, sizeof s, "%.*e", mid - 1, x);
        if (strtod(s, NULL) == x)
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

/* The same by linear search (exact at the powers of two too). */
static int brute_shortest_linear(double x)
{
    char s[48];
    for (int p = 1; p < 17; p++) {
        snprintf(s, sizeof s, "%.*e", p - 1, x);
        if (strtod(s, NULL) == x)
            return p;
    }
    return 17;
}

static void check_digits(double x, int want)
{
    char got[DTOA_BUF], wants[8];
    dtoa_shortest(x, got);
    if (significant_digits(got) != want) {
        snprintf(wants, sizeof wants, "%d dig", want);
        fail("not the shortest", x, got, wants);
    }
}

/* ---- random bit patterns ------------------------------------------------------ */

static void random_part(int part)
{
    long n = samples(), per = (n + RANDOM_PARTS - 1) / RANDOM_PARTS, checked = 0;
    long first = part * per, last = first + per < n ? first + per : n;
    uint64_t s = SEED + (uint64_t)first * GAMMA;
    for (long i = first; i < last; i++) {
        double x = from_bits(splitmix(&s));
        if (!isfinite(x))
            continue; /* NaN and inf patterns: see specials */
        check(x);
        checked++;
    }
    expect_no_failures(checked);
}

Test(dtoa, random_patterns_0)
{
    random_part(0);
}
Test(dtoa, random_patterns_1)
{
    random_part(1);
}
Test(dtoa, random_patterns_2)
{
    random_part(2);
}
Test(dtoa, random_patterns_3)
{
    random_part(3);
}
Test(dtoa, random_patterns_4)
{
    random_part(4);
}
Test(dtoa, random_patterns_5)
{
    random_part(5);
}
Test(dtoa, random_patterns_6)
{
    random_part(6);
}
Test(dtoa, random_patterns_7)
{
    random_part(7);
}

/* The shortest-ness on normal numbers (a subnormal keeps %.15g's 15 digits,
   longer than the shortest: dtoa.h); another stream of patterns. */
static void shortest_part(int part)
{
    long n = samples() / 10, per = (n + SHORTEST_PARTS - 1) / SHORTEST_PARTS, checked = 0;
    long first = part * per, last = first + per < n ? first + per : n;
    uint64_t s = ~SEED + (uint64_t)first * GAMMA;
    for (long i = first; i < last; i++) {
        double x = from_bits(splitmix(&s));
        if (!isnormal(x))
            continue;
        check_digits(x, brute_shortest(x));
        checked++;
    }
    cr_expect_gt(checked, (last - first) * 9 / 10, "too few normal numbers drawn");
    expect_no_failures(checked);
}

Test(dtoa, shortest_0)
{
    shortest_part(0);
}
Test(dtoa, shortest_1)
{
    shortest_part(1);
}

/* ---- edges ---------------------------------------------------------------- */

Test(dtoa, specials)
{
    char buf[DTOA_BUF];
    static const uint64_t nans[] = {UINT64_C(0x7FF8000000000000), UINT64_C(0xFFF8000000000000),
                                    UINT64_C(0x7FF0000000000001), UINT64_C(0x7FFFFFFFFFFFFFFF),
                                    UINT64_C(0xFFF0000000000001)};
    for (size_t i = 0; i < sizeof nans / sizeof nans[0]; i++) {
        cr_expect_eq(dtoa_shortest(from_bits(nans[i]), buf), 4);
        cr_expect_str_eq(buf, "null", "NaN %016" PRIx64, nans[i]);
    }
    cr_expect_eq(dtoa_shortest(INFINITY, buf), 4);
    cr_expect_str_eq(buf, "null");
    cr_expect_eq(dtoa_shortest(-INFINITY, buf), 4);
    cr_expect_str_eq(buf, "null");
    cr_expect_eq(dtoa_shortest(0.0, buf), 1);
    cr_expect_str_eq(buf, "0");
    cr_expect_eq(dtoa_shortest(-0.0, buf), 1);
    cr_expect_str_eq(buf, "0");

    /* A few texts by hand, to read: %g's layout, two-digit exponents. */
    static const struct {
        double x;
        const char *text;
    } cases[] = {
        {1, "1"},
        {-1.5, "-1.5"},
        {0.1, "0.1"},
        {0.1 + 0.2, "0.30000000000000004"},
        {1e-4, "0.0001"},
        {1.2345e-5, "1.2345e-05"},
        {123456789012345.0, "123456789012345"},
        {1e15, "1e+15"},
        {1234567890123456.0, "1234567890123456"},
        {18014398509481984.0, "18014398509481984"}, /* 2^54: 17 digits, no exponent */
        {1e16, "1e+16"},
        {1e100, "1e+100"},
        {DBL_MAX, "1.7976931348623157e+308"},
        {DBL_MIN, "2.2250738585072014e-308"},
        {4.9406564584124654e-324, "4.94065645841247e-324"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        dtoa_shortest(cases[i].x, buf);
        cr_expect_str_eq(buf, cases[i].text);
    }
}

Test(dtoa, subnormals_and_the_smallest_normals)
{
    long checked = 0;
    /* The smallest subnormals, the largest ones, and the smallest normals. */
    for (uint64_t u = 1; u <= 100000; u++, checked += 6) {
        check_both_signs(from_bits(u));
        check_both_signs(from_bits(UINT64_C(0x0010000000000000) - u));     /* largest subnormals */
        check_both_signs(from_bits(UINT64_C(0x0010000000000000) + u - 1)); /* smallest normals */
    }
    uint64_t s = SEED ^ 1;
    for (int i = 0; i < 100000; i++, checked++)
        check(from_bits(splitmix(&s) & UINT64_C(0x800FFFFFFFFFFFFF)));
    check(5e-324);
    check(4.9406564584124654e-324);
    check(2.2250738585072014e-308);
    check(2.2250738585072009e-308);
    expect_no_failures(checked);
}

Test(dtoa, largest_numbers_and_powers_of_ten)
{
    long checked = 0;
    double x = DBL_MAX;
    for (int i = 0; i < 100000; i++, checked += 2) {
        check_both_signs(x);
        x = nextafter(x, 0);
    }
    for (int e = -323; e <= 308; e++) {
        char s[16];
        snprintf(s, sizeof s, "1e%d", e);
        double p = strtod(s, NULL), up = p, down = p;
        check_both_signs(p);
        for (int k = 0; k < 3; k++, checked += 4) {
            up = nextafter(up, INFINITY);
            down = nextafter(down, 0);
            check_both_signs(up);
            check_both_signs(down);
        }
        checked += 2;
    }
    expect_no_failures(checked);
}

Test(dtoa, integers)
{
    long checked = 0;
    for (long i = 0; i <= 1000000; i++, checked += 2)
        check_both_signs((double)i);
    uint64_t s = SEED ^ 2;
    for (int i = 0; i < 1000000; i++, checked++) /* sampled integers up to 2^53 */
        check((double)(splitmix(&s) >> (11 + i % 40)));
    double lo = 9007199254740992.0, hi = lo; /* 2^53 and its neighbours */
    for (int i = 0; i < 100000; i++, checked += 2) {
        check_both_signs(lo);
        check_both_signs(hi);
        lo = nextafter(lo, 0);
        hi = nextafter(hi, INFINITY);
    }
    expect_no_failures(checked);
}

/* Every power of two, where the interval below x is half as wide: the
   identity, the round trip and the digit count (linear search). */
Test(dtoa, all_powers_of_two)
{
    long checked = 0;
    for (int e = -1074; e <= 1023; e++, checked++) {
        double x = ldexp(1.0, e);
        check_both_signs(x);
        if (isnormal(x))
            check_digits(x, brute_shortest_linear(x));
    }
    expect_no_failures(checked);
}

/* Decimals of k = 1 .. 17 random digits with random exponents, read by
   strtod: numbers people write, whose shortest text is often those digits. */
Test(dtoa, random_short_decimals)
{
    long checked = 0;
    uint64_t s = SEED ^ 3;
    for (int k = 1; k <= 17; k++) {
        for (int i = 0; i < 40000; i++) {
            char text[48];
            int n = 0;
            text[n++] = (char)('1' + splitmix(&s) % 9);
            text[n++] = '.';
            for (int j = 1; j < k; j++)
                text[n++] = (char)('0' + splitmix(&s) % 10);
            snprintf(text + n, sizeof text - (size_t)n, "e%d", (int)(splitmix(&s) % 650) - 330);
            double x = strtod(text, NULL);
            if (x == 0 || !isfinite(x))
                continue;
            check(x);
            checked++;
        }
    }
    expect_no_failures(checked);
}

/* ---- every binary exponent -------------------------------------------------- */

/* check(), and dtoa_shortest wrote nothing at or past buf + DTOA_BUF (its
   fixed-size stores may write scratch bytes past the text, not past the
   buffer). */
static void check_guarded(double x)
{
    char got[DTOA_BUF + 16];
    memset(got, 'X', sizeof got);
    dtoa_shortest(x, got);
    for (int i = DTOA_BUF; i < (int)sizeof got; i++)
        if (got[i] != 'X') {
            got[DTOA_BUF - 1] = '\0';
            fail("wrote past DTOA_BUF", x, got, "nothing there");
            break;
        }
    check(x);
}

/* Every exponent field 1 .. 2046 (each decimal scale of the conversion,
   each table entry) with mantissas of every trailing-zero count 0 .. 51
   (the products exact or not, exact halves), the extremes 1, 2, 3 and the
   largest, and the neighbours of the power of two, where the interval is
   asymmetric (mantissa 0 at this exponent, the largest at the one below):
   the identity, the buffer bound, and the digit count (linear search) on
   a part of them. */
Test(dtoa, every_exponent)
{
    long checked = 0;
    uint64_t s = SEED ^ 5;
    const uint64_t mask = (UINT64_C(1) << 52) - 1;
    for (uint64_t e = 1; e <= 2046; e++) {
        const uint64_t hi = e << 52;
        static const uint64_t fixed[] = {0,
                                         1,
                                         2,
                                         3,
                                         (UINT64_C(1) << 52) - 1,
                                         (UINT64_C(1) << 52) - 2,
                                         UINT64_C(1) << 51,
                                         (UINT64_C(1) << 51) + 1};
        for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++, checked += 2) {
            check_guarded(from_bits(hi | fixed[i]));
            check_guarded(-from_bits(hi | fixed[i]));
        }
        for (int j = 0; j < 52; j++, checked += 2) {
            uint64_t m = ((splitmix(&s) | 1) << j) & mask;
            check_guarded(from_bits(hi | m));
            check_guarded(-from_bits(hi | m));
        }
        /* Next to the power of two 2^(e - 1023): the asymmetric interval
           at it, the symmetric ones around (mantissa 1 here, the largest
           mantissa below). */
        double p = from_bits(hi);
        check_digits(p, brute_shortest_linear(p));
        check_digits(nextafter(p, INFINITY), brute_shortest_linear(nextafter(p, INFINITY)));
        if (e > 1)
            check_digits(nextafter(p, 0), brute_shortest_linear(nextafter(p, 0)));
        checked += 3;
    }
    expect_no_failures(checked);
}

/* The products exact and the exact halves (ties to even) occur for small
   binary exponents, where x / 10^k has few binary places: every exponent
   field within 80 of 2^0 with every mantissa from a dense set (the 2^12
   patterns in the top and in the bottom bits). */
Test(dtoa, exact_scales_and_ties)
{
    long checked = 0;
    for (uint64_t e = 1023 - 80; e <= 1023 + 80; e++) {
        for (uint64_t m = 0; m < 4096; m++, checked += 2) {
            check(from_bits((e << 52) | (m << 40)));
            check(from_bits((e << 52) | m));
        }
    }
    expect_no_failures(checked);
}

/* ---- dtoa_long ---------------------------------------------------------------- */

static void check_long(long x)
{
    char got[DTOA_BUF], want[DTOA_BUF];
    int n = dtoa_long(x, got);
    snprintf(want, sizeof want, "%ld", x);
    if (n != (int)strlen(want) || strcmp(got, want) != 0)
        fail("dtoa_long", (double)x, got, want);
}

Test(dtoa, long_integers)
{
    long checked = 0;
    for (long i = -1000000; i <= 1000000; i++, checked++)
        check_long(i);
    for (long p = 1;; p *= 10) { /* 10^0 .. 10^18 and their neighbours */
        check_long(p);
        check_long(p - 1);
        check_long(p + 1);
        check_long(-p);
        check_long(-p + 1);
        check_long(-p - 1);
        checked += 6;
        if (p > LONG_MAX / 10)
            break;
    }
    check_long(LONG_MAX);
    check_long(LONG_MIN);
    check_long(LONG_MIN + 1);
    uint64_t s = SEED ^ 4;
    for (int i = 0; i < 1000000; i++, checked++)
        check_long((long)(splitmix(&s) >> (1 + i % 63)) * (i % 2 ? -1 : 1));
    expect_no_failures(checked);
}
