/* plot_pixels.h — internal: a figure's pixel buffer, on huge pages.
 *
 * A PNG figure of the default size (1200 x 800, cairo's RGB24: 4 bytes a
 * pixel) is 3.84 MB of pixels.  From malloc they are fresh 4 KiB pages,
 * each paid by a page fault at its first touch (cairo's white fill): 940
 * faults a figure, 1 850 for the 4 figures of a default run (the allocator
 * reuses some), at 9 us a fault on the machine measured, 40 % of what the
 * figures added to the run in system time.  Here the buffer is its own
 * anonymous mapping, 2 MiB aligned and a whole number of 2 MiB, advised
 * for transparent huge pages before its first touch: 2 faults a figure
 * where the kernel grants them (THP "always" or "madvise"), 4 KiB pages
 * otherwise (the same contents either way: a hint).
 *
 * (Helper-local: a general large-buffer allocator of the library would
 * replace it; src/signal's FFT buffers advise theirs the same way.) */
#ifndef DS_PLOT_PIXELS_H
#define DS_PLOT_PIXELS_H

#include <stddef.h>

/* A buffer of at least `bytes` bytes, 64-byte aligned (as cairo wants for
 * image data), zeroed; *mapped receives the length to pass to
 * plot_pixels_free.  NULL when out of memory (or when the dentsim/alloc.h
 * failure hook says so: it counts as one allocation). */
void *plot_pixels_alloc(size_t bytes, size_t *mapped);

/* Release a buffer of plot_pixels_alloc (NULL is a no-op). */
void plot_pixels_free(void *p, size_t mapped);

#endif
