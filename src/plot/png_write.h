/* png_write.h — internal: an RGB image to a PNG file (libpng).
 *
 * The figures are drawn by PLplot's memcairo driver into memory and encoded
 * here, rather than by its pngcairo driver, because cairo's PNG writer uses
 * zlib's default level and libpng's adaptive filters: that encoding was 40 %
 * of a default `dentsim run` with its figures.  Here: zlib level 4 and the
 * Up filter (each byte minus the one a row above), which suits line plots
 * on a flat background.  The run with its 4 figures, best of 3: 0.24 s
 * (0.30 s with pngcairo), PNGs 499 kB (457 kB); level 1: 0.23 s, 577 kB;
 * level 6: 0.28 s, 466 kB; the Sub filter at level 1: 835 kB. */
#ifndef DS_PLOT_PNG_WRITE_H
#define DS_PLOT_PNG_WRITE_H

#include <stdio.h>

/* Write the w x h image rgb (3 bytes a pixel, rows top to bottom) to fp as
 * an 8-bit RGB PNG.  Returns 0, or -1 on a libpng or write error (fp stays
 * open either way; the caller closes it). */
int ds_png_write_rgb(FILE *fp, const unsigned char *rgb, int w, int h);

#endif
