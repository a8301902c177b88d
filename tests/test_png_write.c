/* test_png_write.c — the PNG encoder of the figures (src/plot/png_write.c)
 * against libpng's reader (an independent decoder: inflate and the Up
 * filter undone by libpng): every pixel of an image in cairo's RGB24 layout
 * comes back exactly, for noise (every byte differs from the row above),
 * a flat background with lines (the figures' case: rows that repeat), one
 * row, one column, and widths that are not a multiple of the 4 pixels the
 * filter takes at a time; with no spare room after the image (the stream
 * in a buffer of its own), and with room, where the stream is written
 * after the filtered rows: nothing may be written past the room given (a
 * guard band after it must be left as it was). */
#include <png.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "plot/png_write.h"

static uint64_t rng = 0x243F6A8885A308D3ull;
static uint32_t next_u32(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (uint32_t)(rng >> 16);
}

enum { GUARD = 256 };

/* Encode the w x h image of pattern `kind` (0 noise, 1 lines on white) with
 * stride bytes a row and `room` spare bytes after it, decode it, and count
 * the pixels that differ (-1: the file could not be written or read, or a
 * byte of the guard band after the room changed). */
static long round_trip_room(int w, int h, size_t stride, int kind, size_t room)
{
    size_t cap = (size_t)h * stride + room;
    unsigned char *px = calloc(cap + GUARD, 1);
    memset(px + cap, 0xA5, GUARD);
    uint32_t *want = malloc((size_t)w * (size_t)h * sizeof *want);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint32_t v = kind == 0 ? next_u32() & 0xFFFFFFu
                         : (x % 17 == 3 || y % 11 == 5) ? 0x1F77B4u + (uint32_t)(x & 7) * 0x010203u
                                                       : 0xFFFFFFu;
            if (kind == 0 && (x + y) % 5 == 0)
                v |= 0xFF000000u; /* cairo leaves the X byte undefined: it must not matter */
            memcpy(px + (size_t)y * stride + 4u * (size_t)x, &v, 4);
            want[(size_t)y * (size_t)w + (size_t)x] = v & 0xFFFFFFu;
        }
    char path[64];
    snprintf(path, sizeof path, "test_png_write_%d_%d_%d.png", w, h, kind);
    FILE *fp = fopen(path, "wb");
    int st = fp ? ds_png_write_rgb24(fp, px, stride, cap, w, h) : -1;
    if (fp)
        fclose(fp);
    for (size_t i = 0; i < GUARD; i++)
        st |= px[cap + i] != 0xA5;
    long bad = -1;
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    if (st == 0 && png_image_begin_read_from_file(&im, path) && im.width == (png_uint_32)w &&
        im.height == (png_uint_32)h) {
        im.format = PNG_FORMAT_RGB;
        unsigned char *got = malloc(PNG_IMAGE_SIZE(im));
        if (got && png_image_finish_read(&im, NULL, got, 0, NULL)) {
            bad = 0;
            for (size_t i = 0; i < (size_t)w * (size_t)h; i++) {
                uint32_t v = (uint32_t)got[3 * i] << 16 | (uint32_t)got[3 * i + 1] << 8 | got[3 * i + 2];
                bad += v != want[i];
            }
        }
        free(got);
    }
    png_image_free(&im);
    remove(path);
    free(px);
    free(want);
    return bad;
}

static long round_trip(int w, int h, size_t stride, int kind)
{
    return round_trip_room(w, h, stride, kind, 0);
}

int main(void)
{
    check_int("noise 1200 x 800 (cairo's stride) decodes to its pixels", round_trip(1200, 800, 4800, 0), 0);
    check_int("lines on white 1200 x 800 decode to their pixels", round_trip(1200, 800, 4800, 1), 0);
    for (int w = 1; w <= 9; w++) {
        char name[96];
        snprintf(name, sizeof name, "noise %d x 13, stride 4 w: exact", w);
        check_int(name, round_trip(w, 13, 4u * (size_t)w, 0), 0);
        snprintf(name, sizeof name, "lines %d x 13, stride 4 w + 12: exact", w);
        check_int(name, round_trip(w, 13, 4u * (size_t)w + 12u, 1), 0);
    }
    check_int("one row of noise", round_trip(37, 1, 148, 0), 0);
    check_int("one column of noise", round_trip(1, 40, 4, 0), 0);
    /* the figures' buffer: 2 MiB pages, 4 MiB for 1200 x 800, 1.3 MB of room */
    check_int("lines on white, stream in the room after the image",
              round_trip_room(1200, 800, 4800, 1, 4194304 - 3840000), 0);
    check_int("noise, room too small for its stream: a buffer of its own",
              round_trip_room(1200, 800, 4800, 0, 4194304 - 3840000), 0);
    check_int("noise 9 x 13 with one spare byte", round_trip_room(9, 13, 36, 0, 1), 0);
    return check_summary();
}
