/* kurtogram.c — the fast kurtogram, 1/3-binary tree with FFT-domain band
 * filtering (Antoni, "Fast computation of the kurtogram for the detection
 * of transient faults", MSSP 21 (2007) 108-124).
 *
 * Antoni's filter bank is replaced by exact FFT masking: the L bins of a
 * band are moved to baseband (centre bin -> 0) in a buffer of m points whose
 * inverse FFT is the complex envelope c, sampled at m/T (T the record
 * length).  K = <|c|^4>/<|c|^2>^2 - 2 is 0 for Gaussian noise and grows with
 * impulsiveness.  |c|^2 holds frequencies up to L-1 bins and |c|^4 up to
 * 2(L-1), so for m > 2(L-1) both sample means are the exact time averages of
 * the band-limited envelope: K does not depend on m beyond round-off, and m
 * is the smallest of FFTW's fast lengths >= 2L-1 (ds_fft_fast_size: powers
 * of two, 5 2^k, 15 2^k; for n = 480 000 the ten rows of a 48 kHz window
 * transform 5.1 M points, not the 6.3 M of powers of two, and none at 2^19,
 * which FFTW runs at 3x the cost per point of 2^18), or the record's own
 * length when that is enough (see band_length).
 *
 * The record's mean is removed by leaving out bin 0, which is zero in the
 * DFT of x - mean (every other bin is the same as in the DFT of x).
 *
 * Pieces (DS_KURTOGRAM_PIECE, dentsim/signal.h): a record longer than a
 * piece is cut into pieces of equal length Lp that cover it; each is
 * transformed on its own and its bands masked within it (the masking is
 * circular in the piece, as it is in the record for one piece), and each
 * band's <|c|^2>, <|c|^4> are summed over the pieces; K and the power
 * share come from the sums (pieces of one length have comparable moments).
 * The arrays of a piece, 1 MiB each, stay in cache, where the transforms
 * of a 480 000-sample window ran out of it at 2-4.5 G instructions a
 * second (bench/README.md). */
#include "signal/signal_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "dentsim/alloc.h"

_Static_assert(DS_FFT_PLANS_MAX >= DS_KURTOGRAM_MAX_ROWS + 3,
               "an analysis's work set holds every band plan, the piece's and the segments' two");

/* Whether n has no prime factor above 7 (FFTW's codelets cover 2 to 7). */
static bool smooth7(size_t n)
{
    static const size_t p[] = {2, 3, 5, 7};
    for (int i = 0; i < 4 && n > 1; i++)
        while (n % p[i] == 0)
            n /= p[i];
    return n <= 1;
}

/* The transform length for bands of at most L bins of a record of n
 * samples (see the file comment): the record's own length when it is long
 * enough, 7-smooth and no longer than the fast length (its plan shares the
 * twiddles of the record's DFT in the caller's work set, 1.9 M instructions
 * at 480 000 against 21 M for a plan of 491 520: planning a length costs
 * about as much as one transform of it), else the fast length.
 * Non-decreasing in L. */
static size_t band_length(size_t L, size_t n)
{
    size_t need = L < 2 ? 2 : 2 * L - 1, fast = ds_fft_fast_size(need);
    return need <= n && n <= fast && smooth7(n) ? n : fast;
}

/* The FFT buffers of the bands, the scratch of the caller's work set:
 * in = w->a holds the current band at baseband, bins [a, b) at in[0, hi)
 * (centre bin and above) and in[m - lo, m) (below it), lo + hi = b - a, and
 * zeros elsewhere up to cap; out = w->b receives the envelope.  in is zeroed
 * once: bands of a row differ in width by at most one bin, so moving to the
 * next band, or to the next row's m <= cap, clears the few entries the
 * previous band used, not the buffer. */
typedef struct band_buffer {
    ds_fft_work *w; /* borrowed */
    size_t cap;     /* in[0, cap) is zero outside the band */
    size_t m;       /* transform length in use, <= cap */
    size_t lo, hi;  /* extent of the band held, bins */
    size_t n;       /* record length, samples */
} band_buffer;

/* Buffers for bands of up to L bins of a record of n samples. */
static int buffer_init(band_buffer *bb, ds_fft_work *w, size_t L, size_t n, ds_error *err)
{
    size_t cap = band_length(L, n);
    int st = ds_fft_work_reserve(w, cap, err);
    if (st)
        return st;
    memset(w->a, 0, cap * sizeof *w->a);
    *bb = (band_buffer){w, cap, cap, 0, 0, n};
    return DS_OK;
}

/* Switch to transforms of length band_length(L, n) <= cap: the band held
 * is cleared, the buffer is all zero. */
static void buffer_use(band_buffer *bb, size_t L)
{
    size_t m = band_length(L, bb->n);
    if (m == bb->m)
        return;
    fftw_complex *in = bb->w->a;
    memset(in, 0, bb->hi * sizeof *in);
    memset(in + (bb->m - bb->lo), 0, bb->lo * sizeof *in);
    bb->m = m;
    bb->lo = bb->hi = 0;
}

/* Load bins [a, b) of X (0 < a < b, b - a <= m). */
static void buffer_load(band_buffer *bb, const fftw_complex *X, size_t a, size_t b)
{
    size_t m = bb->m, centre = a + (b - a) / 2, lo = centre - a, hi = b - centre;
    fftw_complex *in = bb->w->a;
    if (bb->hi > hi)
        memset(in + hi, 0, (bb->hi - hi) * sizeof *in);
    if (bb->lo > lo)
        memset(in + (m - bb->lo), 0, (bb->lo - lo) * sizeof *in);
    memcpy(in, X + centre, hi * sizeof *in);           /* bins centre .. b-1 */
    memcpy(in + (m - lo), X + a, lo * sizeof *in);     /* bins a .. centre-1 */
    bb->lo = lo;
    bb->hi = hi;
}

/* s2 = sum e_k, s4 = sum e_k^2 over e_k = |c_k|^2, k < m: the sums run in
 * two lanes (even and odd k) added at the end, which the compiler can keep
 * in one vector register (a different order of the additions, so round-off
 * apart the same sums; half the instructions of the one-lane loop). */
static void envelope_moments(const fftw_complex *c, size_t m, double *s2, double *s4)
{
    double a2[2] = {0.0, 0.0}, a4[2] = {0.0, 0.0};
    size_t k = 0;
    for (; k + 2 <= m; k += 2)
        for (size_t j = 0; j < 2; j++) {
            double e = c[k + j][0] * c[k + j][0] + c[k + j][1] * c[k + j][1];
            a2[j] += e;
            a4[j] += e * e;
        }
    for (; k < m; k++) {
        double e = c[k][0] * c[k][0] + c[k][1] * c[k][1];
        a2[0] += e;
        a4[0] += e * e;
    }
    *s2 = a2[0] + a2[1];
    *s4 = a4[0] + a4[1];
}

/* The first bin of a band that starts at bin a: bin 0, the mean, is left
 * out (it is zero in the DFT of x - mean), so a band from 0 holds one bin
 * fewer and the whole half spectrum of n samples needs 2(n/2) - 1 <= n
 * points, the record's own length. */
static size_t first_bin(size_t a) { return a == 0 ? 1 : a; }

/* Bins [a, b) of band i of `bands`: f in [i W, (i+1) W), W = fs/(2 bands);
 * the last band also takes the Nyquist bin. */
static void band_bins(size_t nb, size_t n, int bands, int i, size_t *a, size_t *b)
{
    double per = (double)n / (2.0 * bands); /* bins per band (fractional) */
    *a = (size_t)ceil(i * per);
    *b = (size_t)ceil((i + 1) * per);
    if (i + 1 == bands || *b > nb)
        *b = nb;
}

static size_t piece_length(size_t n) { return n < DS_KURTOGRAM_PIECE ? n : DS_KURTOGRAM_PIECE; }

size_t ds_kurtogram_work_length(size_t n)
{
    size_t Lp = piece_length(n);
    size_t need = band_length(Lp / 2, Lp); /* row 0: a piece's half spectrum from bin 1 */
    return need > Lp ? need : Lp;
}

static int check_input(size_t n, double fs, ds_error *err)
{
    int st = ds_fft_check_length(n, "kurtogram", err);
    if (st)
        return st;
    if (!(fs > 0.0) || !isfinite(fs))
        return ds_error_set(err, DS_ERR_INPUT, "kurtogram: sample rate %g Hz; must be > 0", fs);
    return DS_OK;
}

void ds_kurtogram_free(ds_kurtogram *kg)
{
    if (!kg)
        return;
    free(kg->kurtosis);
    memset(kg, 0, sizeof *kg);
}

/* <|c|^2> and <|c|^4> of the envelope of bins [a, b) of the piece's DFT X
 * (2(b - first_bin(a)) - 1 <= bb->m) into *e2, *e4; 0 for a band of no
 * bins.  *e2 is also the band's power, the sum of |X|^2 over its bins
 * (Parseval). */
static int band_moments(band_buffer *bb, const fftw_complex *X, size_t a, size_t b, double *e2,
                        double *e4, ds_error *err)
{
    a = first_bin(a);
    *e2 = *e4 = 0.0;
    if (b <= a)
        return DS_OK;
    buffer_load(bb, X, a, b);
    size_t m = bb->m;
    int st = ds_fft_c2c(bb->w, m, FFTW_BACKWARD, bb->w->a, bb->w->b, err);
    if (st)
        return st;
    double s2, s4;
    envelope_moments(bb->w->b, m, &s2, &s4);
    *e2 = s2 / (double)m;
    *e4 = s4 / (double)m;
    return DS_OK;
}

/* K = <|c|^4>/<|c|^2>^2 - 2 from the sums over `pieces` pieces of equal
 * length of each piece's moments; NaN for a band of no energy. */
static double sk_of_sums(double e2, double e4, size_t pieces)
{
    if (!(e2 > 0.0))
        return NAN;
    double m2 = e2 / (double)pieces, m4 = e4 / (double)pieces;
    return m4 / (m2 * m2) - 2.0;
}

/* The pieces of a record of n samples (see the file comment): P pieces of
 * Lp = min(n, DS_KURTOGRAM_PIECE) samples, piece p from sample
 * floor(p (n - Lp) / (P - 1)). */
static size_t piece_count(size_t n)
{
    return n <= DS_KURTOGRAM_PIECE ? 1 : (n + DS_KURTOGRAM_PIECE - 1) / DS_KURTOGRAM_PIECE;
}
static size_t piece_start(size_t n, size_t p, size_t pieces)
{
    return pieces < 2 ? 0 : p * (n - DS_KURTOGRAM_PIECE) / (pieces - 1);
}

/* What is done with the DFT X[Lp] of each piece. */
typedef int (*piece_fn)(void *ctx, band_buffer *bb, const fftw_complex *X, size_t Lp,
                        ds_error *err);

/* Call fn on the DFT of every piece of x[n], in order, with one band buffer
 * (sized for the half spectrum of a piece) kept across the pieces.  X, the
 * DFT of the whole x (or NULL), serves a record of one piece.  The pieces'
 * DFTs: the piece copied into w->b (free between the bands), transformed
 * into one array of Lp points reused for every piece: w->piece if it holds
 * Lp points (the streamed analyser's segment DFT), else one of its own. */
static int for_each_piece(ds_fft_work *w, const double *x, const fftw_complex *X, size_t n,
                          piece_fn fn, void *ctx, ds_error *err)
{
    size_t Lp = piece_length(n), pieces = piece_count(n);
    int st = ds_fft_work_reserve(w, ds_kurtogram_work_length(n), err);
    if (st)
        return st;
    band_buffer bb;
    st = buffer_init(&bb, w, Lp / 2, Lp, err);
    if (st)
        return st;
    if (pieces == 1 && X)
        return fn(ctx, &bb, X, Lp, err);
    bool own = !(w->piece && w->piece_cap >= Lp && w->piece != X);
    fftw_complex *Xp = own ? ds_fft_alloc(Lp) : w->piece;
    if (!Xp)
        return ds_error_set(err, DS_ERR_NOMEM, "kurtogram: piece of %zu samples: out of memory",
                            Lp);
    for (size_t p = 0; p < pieces && st == DS_OK; p++) {
        const double *xp = x + piece_start(n, p, pieces);
        for (size_t k = 0; k < Lp; k++) {
            w->b[k][0] = xp[k];
            w->b[k][1] = 0.0;
        }
        st = ds_fft_c2c(w, Lp, FFTW_FORWARD, w->b, Xp, err);
        if (!st)
            st = fn(ctx, &bb, Xp, Lp, err);
    }
    if (own)
        ds_fft_free(Xp);
    return st;
}

/* The kurtogram's sums over the pieces: e2[j], e4[j] for kurtosis[j]. */
typedef struct kurtogram_sums {
    ds_kurtogram *kg;
    const ds_kurtogram_options *opt;
    double *e2, *e4;
} kurtogram_sums;

/* Whether row r is a candidate at all (row 0 always is). */
static bool row_wanted(const ds_kurtogram *kg, int r, const ds_kurtogram_options *opt)
{
    return r == 0 || kg->fs / (2.0 * kg->bands[r]) >= opt->min_bandwidth_hz;
}

/* Add one piece's band moments, every band of every wanted row, to the sums. */
static int kurtogram_piece(void *ctx, band_buffer *bb, const fftw_complex *X, size_t Lp,
                           ds_error *err)
{
    kurtogram_sums *ks = ctx;
    ds_kurtogram *kg = ks->kg;
    size_t nb = Lp / 2 + 1;
    int st = DS_OK;
    for (int r = 0; r < kg->rows && st == DS_OK; r++) {
        if (!row_wanted(kg, r, ks->opt))
            continue;
        int bands = kg->bands[r];
        size_t widest = 0;
        for (int i = 0; i < bands; i++) {
            size_t a, b;
            band_bins(nb, Lp, bands, i, &a, &b);
            a = first_bin(a);
            if (b > a && b - a > widest)
                widest = b - a;
        }
        buffer_use(bb, widest);
        for (int i = 0; i < bands && st == DS_OK; i++) {
            size_t a, b, j = kg->offset[r] + (size_t)i;
            double e2, e4;
            band_bins(nb, Lp, bands, i, &a, &b);
            st = band_moments(bb, X, a, b, &e2, &e4, err);
            ks->e2[j] += e2;
            ks->e4[j] += e4;
        }
    }
    return st;
}

/* The kurtosis of every band from the sums over `pieces` pieces, the power
 * floor, and the best band. */
static void kurtogram_select(kurtogram_sums *ks, size_t pieces)
{
    ds_kurtogram *kg = ks->kg;
    double min_share = ks->opt->min_power_share;
    kg->power = ks->e2[0]; /* row 0's one band is the whole spectrum */
    for (int r = 0; r < kg->rows; r++) {
        int bands = kg->bands[r];
        double width = kg->fs / (2.0 * bands);
        for (int i = 0; i < bands; i++) {
            size_t j = kg->offset[r] + (size_t)i;
            double *K = &kg->kurtosis[j];
            *K = row_wanted(kg, r, ks->opt) ? sk_of_sums(ks->e2[j], ks->e4[j], pieces) : NAN;
            double share = kg->power > 0.0 ? ks->e2[j] / kg->power : 0.0;
            if (r > 0 && share < min_share)
                *K = NAN; /* too little of the power to be evidence */
            /* Strictly larger: on a tie the wider (earlier) band wins. */
            if (isfinite(*K) && (kg->best_row < 0 || *K > kg->best_kurtosis)) {
                kg->best_power_share = share;
                kg->best_row = r;
                kg->best_index = i;
                kg->best_level = kg->level[r];
                kg->best_kurtosis = *K;
                kg->best_lo_hz = i * width;
                kg->best_hi_hz = (i + 1) * width;
            }
        }
    }
}

/* Rows 1, 2, 3, 4, 6, ... 2^K bands with their level labels; returns the
 * number of kurtosis values. */
static size_t layout(ds_kurtogram *kg, int levels)
{
    size_t total = 0;
    int r = 0;
    for (int k = 0; k <= levels; k++) {
        kg->bands[r] = 1 << k;
        kg->level[r] = k;
        kg->offset[r] = total;
        total += (size_t)kg->bands[r++];
        if (k >= 1 && k < levels) { /* the third between 2^k and 2^(k+1) */
            kg->bands[r] = 3 << (k - 1);
            kg->level[r] = k + 0.6;
            kg->offset[r] = total;
            total += (size_t)kg->bands[r++];
        }
    }
    kg->rows = r;
    return total;
}

int ds_kurtogram_from_record(ds_kurtogram *kg, ds_fft_work *w, const double *x,
                             const fftw_complex *X, size_t n, double fs,
                             const ds_kurtogram_options *opt, ds_error *err)
{
    memset(kg, 0, sizeof *kg);
    ds_kurtogram_options o = opt ? *opt : (ds_kurtogram_options){0};
    int levels = o.levels > 0 ? o.levels : 6;
    int st = check_input(n, fs, err);
    if (st)
        return st;
    if (levels > DS_KURTOGRAM_MAX_LEVEL || (opt && opt->levels < 0))
        return ds_error_set(err, DS_ERR_INPUT, "kurtogram: %d levels; accepted 1 to %d",
                            opt ? opt->levels : levels, DS_KURTOGRAM_MAX_LEVEL);
    /* Levels whose bands would hold fewer than 4 bins of a piece carry no
     * information. */
    size_t Lp = piece_length(n);
    while (levels > 1 && (double)Lp / (double)(2u << levels) < 4.0)
        levels--;
    size_t total = layout(kg, levels);
    kg->kurtosis = ds_malloc(total * sizeof *kg->kurtosis);
    double *sums = ds_calloc(2 * total, sizeof *sums);
    if (!kg->kurtosis || !sums) {
        free(sums);
        ds_kurtogram_free(kg);
        return ds_error_set(err, DS_ERR_NOMEM, "kurtogram: out of memory");
    }
    kg->fs = fs;
    kg->best_row = -1;
    kurtogram_sums ks = {kg, &o, sums, sums + total};
    st = for_each_piece(w, x, X, n, kurtogram_piece, &ks, err);
    if (st == DS_OK)
        kurtogram_select(&ks, piece_count(n));
    free(sums);
    if (st == DS_OK && kg->best_row < 0)
        st = ds_error_set(err, DS_ERR_NUMERIC, "kurtogram: the signal has no energy in any band");
    if (st)
        ds_kurtogram_free(kg);
    return st;
}

int ds_kurtogram_compute(ds_kurtogram *kg, const double *x, size_t n, double fs,
                         const ds_kurtogram_options *opt, ds_error *err)
{
    memset(kg, 0, sizeof *kg);
    int st = check_input(n, fs, err);
    if (st)
        return st;
    ds_fft_work w;
    ds_fft_work_init(&w);
    st = ds_kurtogram_from_record(kg, &w, x, NULL, n, fs, opt, err);
    ds_fft_work_free(&w);
    return st;
}

/* A given band's sums over the pieces. */
typedef struct band_sums {
    double lo_hz, hi_hz, fs;
    double e2, e4;
} band_sums;

/* Bins [*a, *b) of the piece's DFT of Lp points in [lo_hz, hi_hz]; DS_ERR_INPUT
 * if none. */
static int given_band_bins(const band_sums *bs, size_t Lp, size_t *a, size_t *b, ds_error *err)
{
    double df = bs->fs / (double)Lp;
    size_t nb = Lp / 2 + 1;
    double fa = ceil(bs->lo_hz / df), fb = floor(bs->hi_hz / df) + 1.0;
    if (fb > (double)nb)
        fb = (double)nb;
    if (!(bs->lo_hz >= 0.0) || !(bs->hi_hz > bs->lo_hz) || fb <= fa)
        return ds_error_set(err, DS_ERR_INPUT,
                            "band %g:%g Hz holds no frequency bin (0 <= lo < hi <= %g Hz)",
                            bs->lo_hz, bs->hi_hz, bs->fs / 2.0);
    *a = (size_t)fa;
    *b = (size_t)fb;
    return DS_OK;
}

static int band_piece(void *ctx, band_buffer *bb, const fftw_complex *X, size_t Lp,
                      ds_error *err)
{
    band_sums *bs = ctx;
    size_t a, b;
    int st = given_band_bins(bs, Lp, &a, &b, err);
    if (st)
        return st;
    buffer_use(bb, b - first_bin(a));
    double e2, e4;
    st = band_moments(bb, X, a, b, &e2, &e4, err);
    bs->e2 += e2;
    bs->e4 += e4;
    return st;
}

int ds_band_kurtosis_from_record(ds_fft_work *w, const double *x, const fftw_complex *X,
                                 size_t n, double fs, double lo_hz, double hi_hz,
                                 double *kurtosis, ds_error *err)
{
    int st = check_input(n, fs, err);
    if (st)
        return st;
    band_sums bs = {lo_hz, hi_hz, fs, 0.0, 0.0};
    size_t a, b;
    st = given_band_bins(&bs, piece_length(n), &a, &b, err); /* before any transform */
    if (!st)
        st = for_each_piece(w, x, X, n, band_piece, &bs, err);
    if (!st)
        *kurtosis = sk_of_sums(bs.e2, bs.e4, piece_count(n));
    return st;
}

int ds_band_kurtosis(const double *x, size_t n, double fs, double lo_hz, double hi_hz,
                     double *kurtosis, ds_error *err)
{
    int st = check_input(n, fs, err);
    if (st)
        return st;
    ds_fft_work w;
    ds_fft_work_init(&w);
    st = ds_band_kurtosis_from_record(&w, x, NULL, n, fs, lo_hz, hi_hz, kurtosis, err);
    ds_fft_work_free(&w);
    return st;
}
