/* png_write.c — see png_write.h. */
#include "png_write.h"

#include <png.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <libdeflate.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "dentsim/alloc.h"

/* a - b in each of the 8 bytes of a word, modulo 256, no borrow crossing
 * bytes: the high bits are set in a and cleared in b so that no byte
 * borrows from the next, then put right by the xor (SWAR subtraction). */
static uint64_t bytes_sub(uint64_t a, uint64_t b)
{
    const uint64_t hi = 0x8080808080808080ull;
    return ((a | hi) - (b & ~hi)) ^ ((a ^ ~b) & hi);
}

/* Pixel word v (cairo's RGB24: 0x00RRGGBB, native order) as its 3 bytes
 * R G B at o. */
static void put_rgb(unsigned char *o, uint32_t v)
{
    o[0] = (unsigned char)(v >> 16);
    o[1] = (unsigned char)(v >> 8);
    o[2] = (unsigned char)v;
}

/* The image's scanlines as PNG filters them (PNG spec. §9): each row, its
 * filter type byte first, with the Up filter (2): every byte minus the byte
 * one row above (0 above the first row).  The difference is taken on
 * cairo's pixel words (a byte's difference is the same in any order of the
 * bytes), 4 pixels at a time in an SSE2 register where there is one, then
 * put in R G B order: about 12 instructions a pixel, where converting each
 * row to R G B bytes first and subtracting those 8 at a time took 16 (45 M
 * against 63 M for a run's 4 figures).  Written over the pixels themselves, h (1 + 3 w)
 * bytes from px: pixel row y is copied (into rows, two rows of 4 w bytes:
 * it and the row above) before filtered row y, which ends before pixel row
 * y + 1 starts (stride >= 4 w >= 3 w + 1), is written.  (A buffer of its own cost
 * 700 fresh pages a figure, more system time than the filter itself.) */
static void filter_up(unsigned char *px, size_t stride, int w, int h, unsigned char *rows)
{
    size_t wb = 4u * (size_t)w, n = (size_t)w;
    unsigned char *cur = rows, *up = rows + wb;
    memset(up, 0, wb);
    for (int y = 0; y < h; y++) {
        memcpy(cur, px + (size_t)y * stride, wb);
        unsigned char *o = px + (size_t)y * (3u * n + 1u);
        *o++ = 2;
        size_t x = 0;
#if defined(__SSE2__) && defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
        /* 4 bytes stored a pixel, the 4th overwritten by the next pixel's:
         * the row's last pixel is left to the loop below, so nothing is
         * written past the row */
        for (; x + 4 < n; x += 4) {
            __m128i d = _mm_sub_epi8(_mm_loadu_si128((const __m128i *)(const void *)(cur + 4 * x)),
                                     _mm_loadu_si128((const __m128i *)(const void *)(up + 4 * x)));
            uint32_t q[4];
            _mm_storeu_si128((__m128i *)(void *)q, d);
            for (int k = 0; k < 4; k++) {
                uint32_t v = __builtin_bswap32(q[k]) >> 8; /* bytes R G B 0 */
                memcpy(o + 3 * (x + (size_t)k), &v, 4);
            }
        }
#endif
        for (; x < n; x++) {
            uint32_t a, b;
            memcpy(&a, cur + 4 * x, 4);
            memcpy(&b, up + 4 * x, 4);
            put_rgb(o + 3 * x, (uint32_t)bytes_sub(a, b));
        }
        unsigned char *t = up;
        up = cur;
        cur = t;
    }
}

/* The zlib stream of the filtered image (libdeflate, level 1), filtered in
 * place in px (its pixels are lost).  The stream is written after the
 * filtered bytes, in px's own spare room [n, cap), when it fits there (a
 * default figure: 1.3 MB of room for a stream of about 70 kB), so that it
 * touches no fresh pages; else into a buffer of the compressor's bound,
 * allocated then.  *z is the stream, *zown what the caller frees (NULL when
 * the stream is inside px), *zn its length.  0, or -1 when out of memory. */
static int idat_stream(unsigned char *px, size_t stride, size_t cap, int w, int h,
                       unsigned char **z, unsigned char **zown, size_t *zn)
{
    size_t n = (size_t)h * ((size_t)w * 3u + 1u);
    unsigned char *rows = ds_malloc(8u * (size_t)w);
    struct libdeflate_compressor *c = rows ? libdeflate_alloc_compressor(1) : NULL;
    *z = *zown = NULL;
    *zn = 0;
    if (c) {
        filter_up(px, stride, w, h, rows);
        if (cap > n && (*zn = libdeflate_zlib_compress(c, px, n, px + n, cap - n)) > 0)
            *z = px + n;
    }
    if (c && *zn == 0) { /* no room in px: the bound, which cannot fail to fit */
        size_t bound = libdeflate_zlib_compress_bound(c, n);
        if ((*z = *zown = ds_malloc(bound)))
            *zn = libdeflate_zlib_compress(c, px, n, *z, bound);
    }
    libdeflate_free_compressor(c);
    free(rows);
    if (*zn == 0) { /* the bound makes 0 impossible but for want of memory */
        free(*zown);
        *z = *zown = NULL;
        return -1;
    }
    return 0;
}

/* libpng writes the signature, the header and the chunks' lengths and
 * CRCs; the image data is one IDAT chunk deflated by libdeflate (libpng's
 * own path deflates through zlib).  libpng reports errors by longjmp to the
 * png_jmpbuf of the write struct. */
int ds_png_write_rgb24(FILE *fp, unsigned char *px, size_t stride, size_t cap, int w, int h)
{
    unsigned char *z, *zown;
    size_t zn;
    if (w <= 0 || h <= 0 || stride < 4u * (size_t)w || cap / stride < (size_t)h)
        return -1; /* filter_up reads 4 w bytes of each row */
    if (idat_stream(px, stride, cap, w, h, &z, &zown, &zn) != 0)
        return -2;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        free(zown);
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(zown);
        return -1;
    }
    png_init_io(png, fp);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
    png_write_info(png, info);
    png_write_chunk(png, (png_const_bytep) "IDAT", z, zn);
    png_write_chunk(png, (png_const_bytep) "IEND", NULL, 0);
    png_write_flush(png);
    png_destroy_write_struct(&png, &info);
    free(zown);
    return 0;
}
