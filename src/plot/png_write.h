/* png_write.h — internal: an RGB image to a PNG file (libpng, libdeflate).
 *
 * The figures are drawn by PLplot's extcairo driver onto a cairo image
 * surface and encoded here, rather than by its pngcairo driver, because
 * cairo's PNG writer uses zlib's default level and libpng's adaptive
 * filters: that encoding was 40 % of a default `dentsim run` with its
 * figures.  Here: the Up filter (each
 * byte minus the one a row above), which suits line plots on a flat
 * background (rows a figure repeats become runs of zeros), and the filtered
 * image deflated by libdeflate at level 1 into one IDAT chunk that libpng
 * frames.  Measured on the 4 figures of a default run (instructions,
 * callgrind): zlib level 4, default strategy 714 M, PNGs 519 kB; zlib level
 * 1 + Z_RLE 352 M, 360 kB; libdeflate level 1 (this) 184 M from RGB bytes,
 * 223 M from cairo's pixel words (the conversion included), 287 kB, the
 * same pixels; libdeflate levels 2-6 twice the instructions for 2-8 %
 * smaller files.  (Earlier, timed: pngcairo 0.30 s against 0.24 s for the
 * zlib encoder at level 4.) */
#ifndef DS_PLOT_PNG_WRITE_H
#define DS_PLOT_PNG_WRITE_H

#include <stddef.h>
#include <stdio.h>

/* Write the w x h image px (cairo's CAIRO_FORMAT_RGB24: a native 32-bit
 * word 0x00RRGGBB a pixel, rows top to bottom, `stride` >= 4 w bytes
 * apart) to fp as an 8-bit RGB PNG; px, `cap` >= stride h bytes long, is
 * used as the filter's buffer (its pixels are overwritten) and, in what the
 * filtered rows leave of its cap, as the compressor's output where that
 * fits.  Returns 0, -1 on a libpng or write error (or cap too small), -2
 * when out of memory (fp stays open either way; the caller closes it). */
int ds_png_write_rgb24(FILE *fp, unsigned char *px, size_t stride, size_t cap, int w, int h);

#endif
