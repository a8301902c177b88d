/* csv_format.c — CSV rows of doubles at 9 significant digits.
 *
 * Written by hand because glibc's printf("%.9g") took about a third of the
 * wall time of a default run (48 000 rows of 5 numbers a simulated second).
 * It prints d.dddddddde±XX: the 9-digit mantissa m is rounded half away from
 * zero from x·10^(8−e), e = floor(log10 x), computed in double precision
 * (one multiplication or division by a tabulated power of ten), so the
 * printed value is within one unit of the 9th digit of x (relative error
 * < 1e-8).  Nine digits resolve far below every physical uncertainty of the
 * model; signal.mat keeps the full doubles.  Non-finite values print as
 * nan/inf/-inf, ±0 as 0, trailing zeros of the fraction are dropped (4.8e4),
 * exponent 0 is omitted.
 *
 * Cost (callgrind, default `dentsim run --no-plots`, 80 002 rows holding
 * 304 004 numbers in signal/spectrum/envelope.csv): the first version
 * (floor(log10), pow, llround, a digit loop with % and /) took 387
 * instructions a number in ds_csv_format and 134.1 M in ds_csv_row
 * inclusive; this one takes 95 a number (ds_csv_format on the same
 * numbers) and 42.6 M in ds_csv_row, of which 10.8 M is fwrite (one call a
 * row, unchanged) and 31.8 M (105 a number) the row itself.
 *
 * The output is byte-identical to the first version's for every double
 * with |x| >= 1e-300 (tests/test_csv_row.c keeps that version as its oracle
 * and compares millions of values), because the same product is rounded:
 *   - e is estimated from the bits of x (exponent plus linear mantissa, in
 *     fixed point), and x·10^(8−e) is accepted only when it rounds to
 *     10^8 < m < 10^9: then x is at least 5e-10 (relative) from a power of
 *     ten, where glibc's floor(log10(x)) (a few ulp) is certainly e too;
 *   - otherwise (near a power of ten: 11 of the run's 304 004 numbers)
 *     csv_put_slow runs the first version's route: e from log10 and its
 *     two corrections;
 *   - the powers of ten are exactly the doubles pow(10, k) returns (glibc
 *     rounds 10^23 and 10^210 one ulp above the nearest double, so those
 *     two entries are hex literals);
 *   - llround(s) becomes trunc(s + 0.5), equal for 0.5 <= s < 2^52.
 * The rest is plain work saved: the 8 fraction digits come from one 64-bit
 * word (SWAR, csv_digits8) in one store, the exponent from a small table,
 * and a row is built in a local buffer and written with one fwrite.
 * The one deliberate change: below 1e-300 the first version overflowed
 * 10^(8−e) to inf and printed garbage; here 10^30 is applied first and the
 * value prints correctly (checked against printf's %.8e). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "dentsim/csv.h"


/* One decade of powers of ten as decimal literals (the compiler rounds each
 * to the nearest double): CSV_DECADE(3) is 1e30, ..., 1e39. */
#define CSV_P10(k) 1e##k
#define CSV_DECADE(h)                                                          \
    CSV_P10(h##0), CSV_P10(h##1), CSV_P10(h##2), CSV_P10(h##3), CSV_P10(h##4), \
        CSV_P10(h##5), CSV_P10(h##6), CSV_P10(h##7), CSV_P10(h##8), CSV_P10(h##9)

/* csv_p10[k] == pow(10.0, k) of glibc for k in [0, 308], bit for bit: the
 * nearest double to 10^k except at k = 23 and k = 210, where pow rounds one
 * ulp up.  Exact for k <= 22. */
static const double csv_p10[309] = {
    CSV_DECADE(), CSV_DECADE(1),
    1e20, 1e21, 1e22, 0x1.52d02c7e14af7p+76 /* 10^23 as pow() rounds it */,
    1e24, 1e25, 1e26, 1e27, 1e28, 1e29,
    CSV_DECADE(3), CSV_DECADE(4), CSV_DECADE(5), CSV_DECADE(6), CSV_DECADE(7),
    CSV_DECADE(8), CSV_DECADE(9), CSV_DECADE(10), CSV_DECADE(11), CSV_DECADE(12),
    CSV_DECADE(13), CSV_DECADE(14), CSV_DECADE(15), CSV_DECADE(16), CSV_DECADE(17),
    CSV_DECADE(18), CSV_DECADE(19), CSV_DECADE(20),
    0x1.8557f31326bbcp+697 /* 10^210 as pow() rounds it */,
    1e211, 1e212, 1e213, 1e214, 1e215, 1e216, 1e217, 1e218, 1e219,
    CSV_DECADE(22), CSV_DECADE(23), CSV_DECADE(24), CSV_DECADE(25), CSV_DECADE(26),
    CSV_DECADE(27), CSV_DECADE(28), CSV_DECADE(29),
    1e300, 1e301, 1e302, 1e303, 1e304, 1e305, 1e306, 1e307, 1e308};

/* "00" "01" ... "99": two decimal digits per lookup. */
static const char csv_pairs[201] = "0001020304050607080910111213141516171819"
                                   "2021222324252627282930313233343536373839"
                                   "4041424344454647484950515253545556575859"
                                   "6061626364656667686970717273747576777879"
                                   "8081828384858687888990919293949596979899";

/* The exponent suffixes for e in [−9, 9] ("" for 0); the 4th byte is the
 * length (it is copied too and overwritten by whatever follows). */
static const char csv_exp_small[19][4] = {
    "e-9\3", "e-8\3", "e-7\3", "e-6\3", "e-5\3", "e-4\3", "e-3\3",
    "e-2\3", "e-1\3", "\0\0\0\0", "e1\0\2", "e2\0\2", "e3\0\2", "e4\0\2",
    "e5\0\2", "e6\0\2", "e7\0\2", "e8\0\2", "e9\0\2"};

/* x·10^(8−e) for x > 0 and e >= −300 with the first version's arithmetic:
 * divide by 10^(e−8) when e >= 8, else multiply by 10^(8−e). */
static inline double csv_scale(double x, int e)
{
    return e >= 8 ? x / csv_p10[e - 8] : x * csv_p10[8 - e];
}

/* llround(s) for 0.5 <= s < 2^52 (half away from zero), as trunc(s + 0.5):
 * in that range s is a multiple of its ulp u <= 0.5, so s + 0.5 is a
 * multiple of u; it is rounded only if it enters the next binade, where the
 * spacing is 2u, and then it lies in [2^k, 2^k + 0.5) and stays there.  So
 * the sum is never rounded up to the next integer.  (The trick fails only
 * below 0.5 and at 2^52 and beyond; scaled mantissas here exceed 10^7.) */
static inline long long csv_round(double s)
{
    return (long long)(s + 0.5);
}

/* The 8 decimal digits of r < 10^8 as byte values 0..9, the first digit in
 * the lowest byte ("SWAR": all lanes of one 64-bit word at once).  r splits
 * into two 4-digit lanes of 32 bits, each into two 2-digit lanes of 16 bits,
 * each into two 1-digit bytes.  A split of lanes v into q = v / d (low half)
 * and v − q·d (high half, w bits up) is (v << w) − q·(d·2^w − 1).  The
 * divisions are multiply-and-shift: (n·10486)>>20 == n/100 for n < 43699 and
 * (n·103)>>10 == n/10 for n < 179; these products stay inside their lanes
 * (< 2^27 in 32 bits, < 2^14 in 16 bits) and the masks drop what the shift
 * brings down from the lane above. */
static inline uint64_t csv_digits8(uint32_t r)
{
    uint64_t q = r / 10000u;
    uint64_t x = ((uint64_t)r << 32) - q * ((10000ull << 32) - 1);
    q = ((x * 10486u) >> 20) & 0x0000007f0000007fu;
    x = (x << 16) - q * ((100u << 16) - 1);
    q = ((x * 103u) >> 10) & 0x000f000f000f000fu;
    return (x << 8) - q * ((10u << 8) - 1);
}

/* Writes m (100000000 <= m < 1000000000) as d.dddddddd without trailing
 * zeros, then the exponent e unless it is 0; returns the end.  Up to 4
 * bytes past the end are scratch. */
static inline char *csv_write(char *p, uint32_t m, int e)
{
    uint32_t lead = m / 100000000u;
    uint32_t frac = m - lead * 100000000u;
    *p++ = (char)('0' + lead);
    if (frac != 0) {
        uint64_t d = csv_digits8(frac) + 0x3030303030303030u; /* to ASCII */
        *p = '.';
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
        d = __builtin_bswap64(d); /* the digits are laid out lowest byte first */
#endif
        memcpy(p + 1, &d, 8);
        p += 9;
        while (p[-1] == '0') /* frac != 0: stops before the '.' */
            p--;
    }
    unsigned k = (unsigned)(e + 9);
    if (k <= 18u) { /* the usual case, |e| <= 9: one 4-byte copy */
        memcpy(p, csv_exp_small[k], 4);
        return p + csv_exp_small[k][3];
    }
    unsigned neg = e < 0, u = neg ? (unsigned)-e : (unsigned)e;
    p[0] = 'e';
    p[1] = '-';
    p += 1 + neg;
    if (u >= 100u) {
        *p++ = (char)('0' + u / 100u);
        u %= 100u;
    }
    memcpy(p, csv_pairs + 2 * u, 2);
    p += 2;
    return p;
}

/* The first version, for x > 0 near a power of ten or below 2^-996
 * (~1.5e-300, subnormals included): e from log10, then its roundings.
 * Below 1e-300 (e < −300) 10^(8−e) would overflow, so 10^30 is applied
 * first — the one place where the output differs from the first version,
 * which printed garbage there. */
static char *csv_put_slow(char *p, double x)
{
    int e = (int)floor(log10(x));
    double scaled = e >= -300 ? csv_scale(x, e) : (x * 1e30) * csv_p10[8 - e - 30];
    long long m = csv_round(scaled);
    if (m >= 1000000000LL) { /* rounding carried into a tenth digit */
        m = csv_round(scaled / 10.0);
        e++;
    } else if (m < 100000000LL) { /* log10 rounded down across a power of ten */
        m = csv_round(scaled * 10.0);
        e--;
    }
    return csv_write(p, (uint32_t)m, e);
}

/* 0 for ±0, nan, inf, -inf, and (sign, then csv_put_slow) for nonzero
 * |x| < 2^-996. */
static char *csv_put_cold(char *p, double x)
{
    if (x == 0.0 || !isfinite(x)) {
        const char *s = x == 0.0 ? "0" : isnan(x) ? "nan" : x > 0 ? "inf" : "-inf";
        size_t n = strlen(s);
        memcpy(p, s, n);
        return p + n;
    }
    if (x < 0) {
        *p++ = '-';
        x = -x;
    }
    return csv_put_slow(p, x);
}

/* Format any double into p; returns the end (at most 16 bytes written). */
static inline char *csv_put(char *p, double x)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    uint64_t mag = bits & ~((uint64_t)1 << 63);
    uint64_t hi = mag >> 32; /* biased exponent (11 bits), top 20 mantissa bits */
    /* Biased exponent in [1023 − 996, 0x7fe], |x| in [2^-996, DBL_MAX], here
     * (one unsigned comparison); 0, nan, inf and tiny values go cold. */
    if (hi - (27u << 20) >= (0x7ffu - 27u) << 20)
        return csv_put_cold(p, x);
    *p = '-'; /* kept only for negative x */
    p += bits >> 63;
    memcpy(&x, &mag, sizeof x); /* |x| */
    /* e estimates floor(log10 x) from log2 x ≈ hi/2^20 − 1023 (exponent,
     * and the mantissa as a linear fraction, which is below log2 of it), in
     * fixed point: floor(log10 2·hi/2^20 − 1023·log10 2)
     * = floor((hi·⌊log10 2·2^22⌉ + ⌊(308 − 1023 log10 2)·2^42⌉) / 2^42) − 308.
     * It is the exponent or, for ~2 % of values (mantissas just above a power
     * of ten), one less; correctness does not depend on it, since only
     * 10^8 < m < 10^9 is accepted below.  |x| >= 2^-996 gives e >= −300, so
     * 10^(8−e) is finite. */
    uint64_t t = (hi * 1262611u + 203693042552u) >> 42; /* e + 308 */
    int e = (int)t - 308;
    /* csv_scale(x, e), indexed by t directly */
    double scaled = t < 316 ? x * csv_p10[316 - t] : x / csv_p10[t - 316];
    long long m = csv_round(scaled);
    /* Hot: 10^8 < m < 10^9, i.e. x at least 5e-10 (relative) away from
     * the powers of ten 10^e and 10^(e+1), where floor(log10(x)) of glibc
     * (a few ulp) is certainly e, so the first version rounded this same
     * product and took no correction branch.  One unsigned comparison
     * tests both ends. */
    if ((unsigned long long)(m - 100000001) >= 899999999u) {
        if (m >= 1000000000LL) { /* the estimate was low */
            e++;
            m = csv_round(csv_scale(x, e));
        }
        /* Near a power of ten: the first version's route, which takes e
         * from log10 (one off there at times) and carries into a tenth
         * digit; its double roundings must be reproduced. */
        if ((unsigned long long)(m - 100000001) >= 899999999u)
            return csv_put_slow(p, x);
    }
    return csv_write(p, (uint32_t)m, e);
}

int ds_csv_format(char *buf, double x)
{
    return (int)(csv_put(buf, x) - buf);
}

/* The abscissa t (time, frequency) in fixed point: t rounded to 10^-d with
 * d = 12, or fewer where t·10^d would exceed 2^53 (so the product and its
 * rounding are exact integers), trailing zeros dropped.  9 significant
 * digits would resolve 1 µs at t = 1000 s, 5 % of a 48 kHz sample; this
 * resolves 1 ps up to t = 9007 s and 10^-d s beyond.  At most 17 bytes
 * written (t < 1e9: q < 2^53 has at most 16 digits, and the '.'; the
 * fraction's dropped zeros among them); outside [0, 1e9) or for non-finite
 * t, the 9-digit form.
 *
 * The text equals that of the first version (llround, then a digit loop
 * of % and / for each part, trailing zeros divided off; tests/test_csv_row.c
 * keeps it as the oracle): the rounding is llround's for s below 2^52
 * (csv_round, s >= 0.5; 0 below), the digits come two a lookup, and the
 * fraction is written whole, then its trailing zeros dropped from the text.
 * A spectrum's row through ds_csv_row took about 430 instructions, 190 of
 * them this abscissa; through ds_csv_series it takes 238 (bench/README.md). */
static const uint64_t csv_p10u[13] = {
    1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull, 10000000ull,
    100000000ull, 1000000000ull, 10000000000ull, 100000000000ull, 1000000000000ull};

/* The k decimal digits of v < 10^k (leading zeros kept) at p; k <= 19. */
static inline void csv_put_digits(char *p, uint64_t v, int k)
{
    while (k >= 2) {
        k -= 2;
        memcpy(p + k, csv_pairs + 2 * (v % 100u), 2);
        v /= 100u;
    }
    if (k)
        p[0] = (char)('0' + v);
}

/* The number of decimal digits of v (1 for 0); v < 10^12. */
static inline int csv_ndigits(uint64_t v)
{
    int k = 1;
    while (k < 12 && v >= csv_p10u[k])
        k++;
    return k;
}

static char *csv_put_fixed(char *p, double t)
{
    if (!(t >= 0.0 && t < 1e9))
        return csv_put(p, t);
    int d = 12;
    double s = t * (double)csv_p10u[12];
    while (d > 0 && s >= 9007199254740992.0)
        s = t * (double)csv_p10u[--d];
    uint64_t q = s < 4503599627370496.0 ? (s < 0.5 ? 0 : (uint64_t)csv_round(s))
                                        : (uint64_t)llround(s);
    uint64_t ip, fp;
    if (d == 12) { /* the usual case: a constant divisor */
        ip = q / 1000000000000ull;
        fp = q - ip * 1000000000000ull;
    } else {
        ip = q / csv_p10u[d];
        fp = q - ip * csv_p10u[d];
    }
    int k = csv_ndigits(ip); /* ip <= 10^9: t just below 1e9 rounds up to it */
    csv_put_digits(p, ip, k);
    p += k;
    if (fp) {
        *p++ = '.';
        csv_put_digits(p, fp, d);
        p += d;
        while (p[-1] == '0') /* fp != 0: stops before the '.' */
            p--;
    }
    return p;
}

int ds_csv_row(FILE *fp, double t, const double *v, int n)
{
    char buf[24 * (DS_CSV_MAX_COLUMNS + 1)]; /* 16 (+4 scratch) bytes a number */
    char *p = csv_put_fixed(buf, t);
    for (int i = 0; i < n; i++) { /* one call site, so csv_put is inlined */
        *p++ = ',';
        p = csv_put(p, v[i]);
        if (p > buf + sizeof buf - 24) { /* a longer row goes out in pieces */
            size_t len = (size_t)(p - buf);
            if (fwrite(buf, 1, len, fp) != len)
                return -1;
            p = buf;
        }
    }
    *p++ = '\n';
    size_t len = (size_t)(p - buf);
    return fwrite(buf, 1, len, fp) == len ? 0 : -1;
}

/* A block of rows "j·dt,v[j]\n" is gathered before one fwrite: the call
 * and its copy cost about 115 instructions a row, as much as a number. */
int ds_csv_series(FILE *fp, double dt, const double *v, size_t n)
{
    char buf[65536];
    char *p = buf, *end = buf + sizeof buf - 2 * 24; /* room for one more row */
    for (size_t j = 0; j < n; j++) {
        p = csv_put_fixed(p, (double)j * dt);
        *p++ = ',';
        p = csv_put(p, v[j]);
        *p++ = '\n';
        if (p > end || j + 1 == n) {
            size_t len = (size_t)(p - buf);
            if (fwrite(buf, 1, len, fp) != len)
                return -1;
            p = buf;
        }
    }
    return 0;
}
