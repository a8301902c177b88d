/* test_h5_chunk.c — a row-set chunk as h5_chunk.c encodes it decodes, by
 * zlib's inflate (the decoder behind HDF5's deflate filter, independent of
 * libdeflate) and the shuffle written out byte by byte, to the chunk's exact
 * bytes: noise (every plane stored, the deflate filter marked skipped), a
 * regular 1 s time column chunk after chunk (to under a quarter), a smooth
 * signal with noisy low bytes (stored planes, then packed ones) in a chunk
 * whose stored part needs several stored blocks (> 65535 bytes), and
 * chunks of 1 and 3 values.  The 8 x 8 transpose shuffle equals the byte
 * loop for every count of values from 1 to 80. */
#include <math.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <libdeflate.h>
#include <zlib.h>

#include "check.h"
#include "output/h5_chunk.h"

/* HDF5's shuffle as its definition reads: plane j, value i = byte j of i. */
static void shuffle_bytes(const unsigned char *in, size_t n, unsigned char *out)
{
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < 8; j++)
            out[j * n + i] = in[8 * i + j];
}

static uint64_t rng = 0x9E3779B97F4A7C15ull;
static uint64_t next_u64(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

/* Encode v (n doubles), decode through zlib and the byte shuffle; checks the
 * round trip and returns the encoded size (*mask: the filter mask). */
static size_t round_trip_from(const char *what, const double *v, size_t n, unsigned *p0,
                              uint32_t *mask)
{
    size_t bytes = 8 * n;
    unsigned char *shuf = malloc(bytes), *out = malloc(bytes), *back = malloc(bytes + 16);
    unsigned char *want = malloc(bytes);
    struct libdeflate_compressor *c = libdeflate_alloc_compressor(1);
    const unsigned char *data = NULL;
    size_t size = ds_h5_chunk_encode(c, (const unsigned char *)v, bytes, shuf, out, p0, &data, mask);
    shuffle_bytes((const unsigned char *)v, n, want);
    char name[200];
    if (*mask == 0) {
        uLongf got = (uLongf)(bytes + 16);
        int zs = uncompress(back, &got, data, (uLong)size);
        snprintf(name, sizeof name, "%s: zlib inflates the stream (status %d)", what, zs);
        check_true(name, zs == Z_OK && got == bytes);
    } else {
        memcpy(back, data, size);
        snprintf(name, sizeof name, "%s: stored whole when deflate does not shrink it", what);
        check_true(name, size == bytes && *mask == 2u);
    }
    snprintf(name, sizeof name, "%s: the decoded planes are the chunk shuffled", what);
    check_true(name, memcmp(back, want, bytes) == 0);
    libdeflate_free_compressor(c);
    free(shuf);
    free(out);
    free(back);
    free(want);
    return size;
}

/* A row set's first chunk. */
static size_t round_trip(const char *what, const double *v, size_t n, uint32_t *mask)
{
    unsigned p0 = DS_H5_P0_UNKNOWN;
    return round_trip_from(what, v, n, &p0, mask);
}

static void test_shuffle(void)
{
    unsigned char in[8 * 80], a[8 * 80], b[8 * 80];
    for (size_t i = 0; i < sizeof in; i++)
        in[i] = (unsigned char)next_u64();
    int same = 1;
    for (size_t n = 1; n <= 80; n++) { /* blocks of 16 and 8 and the rest */
        ds_h5_shuffle8(in, n, a);
        shuffle_bytes(in, n, b);
        same &= memcmp(a, b, 8 * n) == 0;
    }
    check_true("the transpose shuffle equals the byte loop for 1 to 80 values", same);
}

int main(void)
{
    test_shuffle();
    enum { N = 8192, BIG = 48000 };
    double *v = malloc(BIG * sizeof *v);
    uint32_t mask;

    for (size_t i = 0; i < N; i++) { /* random bit patterns: every plane noise */
        uint64_t u = next_u64();
        memcpy(&v[i], &u, sizeof u);
    }
    size_t z = round_trip("random doubles", v, N, &mask);
    check_int("random doubles: the deflate filter is marked skipped", (long)mask, 2);

    /* a run's time column, 1 s from 0.05 s at 48 kHz, chunk after chunk: its
     * planes pack by LZ77 over more than the 1 KiB probe (the first chunk's
     * lower planes are judged not to and stored; later chunks find them) */
    size_t zt = 0;
    unsigned pt = DS_H5_P0_UNKNOWN;
    for (size_t c0 = 0; c0 < BIG; c0 += N) {
        size_t m = BIG - c0 < N ? BIG - c0 : N;
        for (size_t i = 0; i < N; i++)
            v[i] = i < m ? 0.05 + (double)(c0 + i) / 48000.0 : 0.0;
        zt += round_trip_from("a time column t = 0.05 s + k / 48 kHz", v, N, &pt, &mask);
    }
    check_true("a 1 s time column packs to under a quarter (72 kB of 384 kB)", zt < 8 * BIG / 4);

    for (size_t i = 0; i < BIG; i++) /* smooth, with noisy low mantissa bytes */
        v[i] = 1e-5 * sin(2.0 * M_PI * 107.0 * (double)i / 48000.0) *
               (1.0 + 1e-9 * (double)(next_u64() >> 11) / 9007199254740992.0);
    z = round_trip("a smooth signal in a 384 kB chunk", v, BIG, &mask);
    /* its planes 0-2 are noise: at least 2 x 48000 bytes stored, > 65535 */
    check_true("a smooth signal: compressed, its stored planes in several blocks",
               mask == 0 && z < 8 * BIG && z > 2 * BIG);

    /* the chunks after a row set's first start from its packed planes: a
     * signal that turns from smooth to noise and back */
    unsigned p0 = DS_H5_P0_UNKNOWN, seen[3];
    for (int k = 0; k < 3; k++) {
        for (size_t i = 0; i < N; i++) {
            uint64_t u = next_u64();
            v[i] = sin((double)i / 500.0);
            if (k == 1)
                memcpy(&v[i], &u, sizeof u);
        }
        round_trip_from(k == 1 ? "noise after a smooth chunk" : "a smooth chunk after another",
                        v, N, &p0, &mask);
        seen[k] = p0;
    }
    check_true("the packed planes follow the signal: smooth, noise (none), smooth",
               seen[0] < 8 && seen[1] == 8 && seen[2] == seen[0]);
    round_trip("one value", v, 1, &mask);
    round_trip("three values", v, 3, &mask);
    free(v);
    return check_summary();
}
