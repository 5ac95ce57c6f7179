/*
 * dtoa.h - exact, fast decimal text of numbers for the JSON output.
 *
 * dtoa_shortest() writes a double as the shortest decimal that reads back
 * (strtod) to exactly the same double, found with Schubfach (Raffaello
 * Giulietti, "The Schubfach way to render doubles", 2020), or at the powers
 * of two with Ryu (Ulf Adams, "Ryu: fast float-to-string conversion", PLDI
 * 2018), laid out like printf's %g.
 * Its text is byte for byte what the service printed before with snprintf
 * ("the shortest of %.15g, %.16g, %.17g that reads back"), tested against
 * that code in tests/test_dtoa.c.
 *
 * Thread-safe: no global state, no allocation; no locale either, except on
 * the snprintf path kept for a few inputs (below), as before.
 */
#ifndef COLIMPACT_DTOA_H
#define COLIMPACT_DTOA_H

#define DTOA_BUF 32 /* bytes of buf for either function (at most 25 are used) */

/* x as JSON number text, NUL-terminated, into buf (at least DTOA_BUF
   bytes); returns the length without the NUL.  The text is what
       for (p = 15; p <= 17; p++) if (strtod(%.{p}g of x) == x) break;
   ends with.  But for the inputs named last, that is %.{P}g with
   P = max(15, k), k the digit count of the shortest round trip: exponent
   form (e+XX / e-XX, at least two exponent digits) iff the decimal
   exponent X of the first digit has X < -4 or X >= P, no trailing zeros,
   no trailing '.', '-' for negative numbers.  Both zeros give "0", NaN and
   +-inf give "null".  Subnormal numbers (|x| < 2.2250738585072014e-308),
   where %.15g is not the shortest, keep the old text too (15 correctly
   rounded digits when they read back): they still go through that
   snprintf code.  46 powers of two, whose correctly rounded 16 digits do
   not read back although a 16-digit decimal does, get the correctly
   rounded 17 digits, as before.  Every normal number goes through
   Schubfach but the powers of two, through Ryu. */
int dtoa_shortest(double x, char *buf);

/* x in decimal, NUL-terminated, into buf (at least DTOA_BUF bytes), the
   same text as snprintf("%ld"); returns the length without the NUL. */
int dtoa_long(long x, char *buf);

#endif
