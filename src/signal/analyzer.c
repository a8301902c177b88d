/* analyzer.c — the streamed analysis of a record (dentsim/signal.h,
 * docs/model.md section 10): statistics as the samples come, the envelope
 * band from the kurtogram of the record's first window, then Welch
 * segments of the amplitude and squared-envelope spectra.
 *
 * Two phases.  Until the band is known the samples are held (`win`, at most
 * W of them, in one buffer of min(expected length, W) samples when the
 * caller announced the length).  When the window is full — or at the end of
 * a shorter record — the segment buffers are allocated, the band is chosen
 * from the held samples in them (the kurtogram by pieces of the window: its
 * scratch is the segments' work set, its piece DFT the segments' X), the
 * window's segments are processed, and the samples after its last segment
 * start move to the front of the window's buffer, which from then on is the
 * segment buffer; a segment is processed whenever it holds L samples, and
 * the last L - hop of them stay for the next one.  Invariants: phase 1:
 * nwin <= W, seg unused; phase 2: win NULL, nseg < L samples buffered, they
 * are the record from the next segment's start.
 *
 * Memory (ds_large_alloc: buffers of 256 KiB or more in whole 2 MiB pages):
 * the window phase W samples (8 bytes each); from the band choice on,
 * X and two scratch arrays of max(L, a kurtogram piece) points (3 x 16 bytes
 * a point) and the two Welch sums (8 bytes a bin each), with the window's
 * buffer kept as the segment buffer.  Every buffer is allocated once: each
 * fresh page costs a page fault (bench/README.md, "Page faults").
 *
 * A segment costs three transforms of L points: its DFT X (which gives the
 * amplitude spectrum through the frequency-domain Hann window, spectrum.c),
 * the inverse DFT of X masked to the band (the analytic band signal z) and
 * the DFT of |z|^2 minus its mean (envelope.c). */
#include "signal/signal_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dentsim/alloc.h"

struct ds_analyzer {
    double fs;                /* Hz */
    bool have_freqs;
    ds_frequencies freqs;     /* Hz */
    ds_analysis_options opt;
    ds_moments moments;       /* of every sample added */
    size_t n;                 /* samples added */
    int status;               /* sticky error */
    size_t L, hop;            /* segment and hop, samples; L = 0: whole record */
    size_t W;                 /* window, samples (>= L); SIZE_MAX: the whole record */
    ds_analysis res;          /* fs, band fields; spectra at the end */
    bool streaming;           /* phase 2: the band is known */
    double *win;              /* phase 1: the held record; owned (ds_large_alloc) */
    size_t nwin, capwin;
    size_t expect;            /* samples the record is expected to have; 0: unknown */
    double *seg;              /* phase 2: L samples (in the window's buffer, >= L);
                                 owned (ds_large_alloc) */
    size_t nseg;
    fftw_complex *X;          /* L points: a segment's DFT; owned; also the
                                 kurtogram's piece DFT (w.piece) */
    ds_fft_work w;            /* plans of length L and the kurtogram's; scratch a
                                 (the segment, then the envelope's) and b */
    size_t jlo, jhi;          /* the band's bins at length L */
    ds_welch spec, env;       /* the two Welch sums */
};

static int check_options(const ds_analysis_options *o, double fs, ds_error *err)
{
    if (!(fs > 0.0) || !isfinite(fs))
        return ds_error_set(err, DS_ERR_INPUT, "analysis: sample rate %g Hz; must be > 0", fs);
    if (!(o->overlap >= 0.0 && o->overlap <= 0.95))
        return ds_error_set(err, DS_ERR_INPUT, "analysis: overlap %g; accepted 0 to 0.95",
                            o->overlap);
    if (!(o->segment_s >= 0.0) || !(o->window_s >= 0.0) || !isfinite(o->segment_s) ||
        !isfinite(o->window_s))
        return ds_error_set(err, DS_ERR_INPUT,
                            "analysis: segment %g s, window %g s; each must be >= 0",
                            o->segment_s, o->window_s);
    if (o->segment_s > 0.0 && o->segment_s * fs < 16.0)
        return ds_error_set(err, DS_ERR_INPUT,
                            "analysis: a segment of %g s is %g samples at %g Hz; at least 16",
                            o->segment_s, o->segment_s * fs, fs);
    if (o->segment_s * fs > (double)(1u << 30))
        return ds_error_set(err, DS_ERR_INPUT, "analysis: a segment of %g s at %g Hz is over "
                            "2^30 samples", o->segment_s, fs);
    return DS_OK;
}

int ds_analyzer_alloc(ds_analyzer **out, double fs, const ds_frequencies *freqs,
                      const ds_analysis_options *opt, ds_error *err)
{
    *out = NULL;
    ds_analysis_options o;
    if (opt)
        o = *opt;
    else
        ds_analysis_options_default(&o);
    int st = check_options(&o, fs, err);
    if (st)
        return st;
    ds_analyzer *z = ds_calloc(1, sizeof *z);
    if (!z)
        return ds_error_set(err, DS_ERR_NOMEM, "analysis: out of memory");
    z->fs = fs;
    z->opt = o;
    z->have_freqs = freqs != NULL;
    if (freqs)
        z->freqs = *freqs;
    ds_moments_init(&z->moments);
    z->L = (size_t)llround(o.segment_s * fs);
    z->hop = (size_t)floor((double)z->L * (1.0 - o.overlap));
    if (z->hop < 1)
        z->hop = 1;
    double wn = round(o.window_s * fs);
    z->W = z->L == 0 || o.window_s == 0.0 || wn >= (double)SIZE_MAX ? SIZE_MAX : (size_t)wn;
    if (z->W < z->L)
        z->W = z->L;
    z->res.fs = fs;
    ds_fft_work_init(&z->w);
    *out = z;
    return DS_OK;
}

size_t ds_analyzer_count(const ds_analyzer *z) { return z->n; }

void ds_analyzer_expect(ds_analyzer *z, size_t n) { z->expect = n; }

/* One segment of L samples into both Welch sums. */
static int segment(ds_analyzer *z, const double *x, ds_error *err)
{
    size_t L = z->L;
    fftw_complex *in = z->w.a;
    for (size_t k = 0; k < L; k++) {
        in[k][0] = x[k];
        in[k][1] = 0.0;
    }
    int st = ds_fft_c2c(&z->w, L, FFTW_FORWARD, in, z->X, err);
    if (st)
        return st;
    ds_welch_add(&z->spec, z->X);
    st = ds_envelope_dft(&z->w, z->X, L, z->jlo, z->jhi, err);
    if (!st)
        ds_welch_add(&z->env, z->w.b);
    return st;
}

/* The segment phase's transform buffers, allocated before the band is
 * chosen so that the kurtogram works in them too (its pieces' scratch and
 * DFT): every fresh page is a fault, so the analysis touches one set of
 * buffers, not one for each phase (bench/README.md, "Page faults"). */
static int stream_buffers(ds_analyzer *z, ds_error *err)
{
    size_t L = z->L, kw = ds_kurtogram_work_length(z->nwin);
    size_t piece = z->nwin < DS_KURTOGRAM_PIECE ? z->nwin : DS_KURTOGRAM_PIECE;
    size_t nx = L > piece ? L : piece; /* X doubles as a kurtogram piece's DFT */
    z->X = ds_fft_alloc(nx);
    if (!z->X)
        return ds_error_set(err, DS_ERR_NOMEM, "analysis: segments of %zu samples: out of "
                            "memory", L);
    z->w.piece = z->X;
    z->w.piece_cap = nx;
    int st = ds_fft_work_reserve(&z->w, L > kw ? L : kw, err);
    if (!st)
        st = ds_welch_init(&z->spec, L, err);
    if (!st)
        st = ds_welch_init(&z->env, L, err);
    return st;
}

/* Phase 1 -> 2: the band from the nwin held samples, their segments, the
 * rest moved to the start of the window's buffer, which becomes the
 * segment buffer (capwin >= L: W >= L, or nwin > L at the end of the
 * record). */
static int start_streaming(ds_analyzer *z, ds_error *err)
{
    int st = stream_buffers(z, err);
    if (!st)
        st = ds_analysis_band(&z->res, &z->w, z->win, z->nwin,
                              z->have_freqs ? &z->freqs : NULL, &z->opt, err);
    if (!st) {
        st = ds_envelope_band_bins(z->L, z->fs, z->res.band_lo_hz, z->res.band_hi_hz, &z->jlo,
                                   &z->jhi, err);
        if (st)
            return ds_error_prefix(err, "analysis segment of %zu samples", z->L);
    }
    size_t start = 0;
    for (; st == DS_OK && start + z->L <= z->nwin; start += z->hop)
        st = segment(z, z->win + start, err);
    if (st)
        return st;
    z->nseg = z->nwin > start ? z->nwin - start : 0; /* < L */
    if (z->nseg)
        memmove(z->win, z->win + start, z->nseg * sizeof *z->win);
    z->seg = z->win;
    z->win = NULL;
    z->nwin = z->capwin = 0;
    z->streaming = true;
    return DS_OK;
}

/* The window's capacity after cap samples (0: none yet): first the
 * expected length of the record if known, else 4096 samples, then
 * doubling (at least 4096); never beyond W. */
static size_t hold_capacity(const ds_analyzer *z, size_t cap)
{
    size_t next = cap ? (cap <= SIZE_MAX / 2 ? 2 * cap : SIZE_MAX)
                      : (z->expect ? z->expect : 4096);
    if (cap && next < 4096)
        next = 4096;
    return next < z->W ? next : z->W;
}

/* Phase 1: hold x.  The buffer is allocated once at its final size when
 * the record's length was announced (ds_analyzer_expect): a new buffer's
 * pages are each a fault at their first touch, and growing copies into
 * fresh ones (bench/README.md, "Page faults"). */
static int hold(ds_analyzer *z, double x, ds_error *err)
{
    if (z->nwin == z->capwin) {
        size_t cap = hold_capacity(z, z->capwin);
        double *d = cap <= SIZE_MAX / sizeof *d ? ds_large_alloc(cap * sizeof *d) : NULL;
        if (!d)
            return ds_error_set(err, DS_ERR_NOMEM, "analysis: holding %zu samples: out of "
                                "memory", cap);
        if (z->nwin)
            memcpy(d, z->win, z->nwin * sizeof *d);
        ds_large_free(z->win);
        z->win = d;
        z->capwin = cap;
    }
    z->win[z->nwin++] = x;
    return z->nwin == z->W ? start_streaming(z, err) : DS_OK;
}

/* Phase 2: buffer x; a full buffer is a segment, its last L - hop samples
 * the start of the next. */
static int buffer(ds_analyzer *z, double x, ds_error *err)
{
    z->seg[z->nseg++] = x;
    if (z->nseg < z->L)
        return DS_OK;
    int st = segment(z, z->seg, err);
    size_t keep = z->L - z->hop;
    memmove(z->seg, z->seg + z->hop, keep * sizeof *z->seg);
    z->nseg = keep;
    return st;
}

int ds_analyzer_add(ds_analyzer *z, const double *x, size_t n, ds_error *err)
{
    if (z->status)
        return z->status;
    int st = DS_OK;
    for (size_t k = 0; k < n && st == DS_OK; k++) {
        if (!isfinite(x[k])) {
            st = ds_error_set(err, DS_ERR_INPUT, "statistics: sample %zu is not finite", z->n);
            break;
        }
        ds_moments_add(&z->moments, x[k]);
        z->n++;
        st = z->streaming ? buffer(z, x[k], err) : hold(z, x[k], err);
    }
    z->status = st;
    return st;
}

/* The spectra at the end of the record. */
static int finish_spectra(ds_analyzer *z, ds_error *err)
{
    const ds_frequencies *f = z->have_freqs ? &z->freqs : NULL;
    if (!z->streaming && (z->L == 0 || z->nwin <= z->L))
        return ds_analysis_whole(&z->res, z->win, z->nwin, f, &z->opt, err);
    int st = z->streaming ? DS_OK : start_streaming(z, err);
    if (st)
        return st;
    ds_welch_finish(&z->spec, &z->res.spectrum, z->fs);
    ds_welch_finish(&z->env, &z->res.envelope, z->fs);
    return DS_OK;
}

int ds_analyzer_finish(ds_analyzer *z, ds_analysis *a, ds_error *err)
{
    memset(a, 0, sizeof *a);
    int st = z->status;
    if (!st && z->n < 2)
        st = ds_error_set(err, DS_ERR_INPUT, "statistics: %zu samples; need at least 2", z->n);
    if (!st)
        st = finish_spectra(z, err);
    if (!st) {
        ds_moments_stats(&z->moments, &z->res.stats);
        z->res.n = z->n;
        st = ds_analysis_lines(&z->res, z->have_freqs ? &z->freqs : NULL, err);
    }
    z->status = st ? st : DS_ERR_INPUT; /* finished: no more samples */
    if (st) {
        ds_analysis_free(&z->res);
        return st;
    }
    *a = z->res;
    memset(&z->res, 0, sizeof z->res);
    return DS_OK;
}

void ds_analyzer_free(ds_analyzer *z)
{
    if (!z)
        return;
    ds_large_free(z->win);
    ds_large_free(z->seg);
    ds_fft_free(z->X);
    ds_fft_work_free(&z->w);
    ds_welch_free(&z->spec);
    ds_welch_free(&z->env);
    ds_analysis_free(&z->res);
    free(z);
}
