/* dentsim/alloc.h — the library's allocation functions and their test hook.
 *
 * Every allocation the library itself makes goes through ds_malloc,
 * ds_calloc or ds_realloc (those inside GSL, FFTW's plans, cJSON and matio
 * do not, nor the output files' stream buffers, whose absence costs only
 * speed: dentsim/outfile.h); what they return is released with free() or ds_free(), which are
 * the same.  Callers may keep freeing the library's results with free().
 *
 * The hook, as SQLite's and Lua's test suites have: ds_alloc_fail_at(n)
 * makes the n-th allocation counted from that call (n = 1: the next one)
 * return NULL, and every one after it succeed again; n = 0 switches it off.
 * tests/test_alloc_failure.c fails each allocation of a default run in
 * turn and checks a clean DS_ERR_NOMEM with nothing leaked (ASan).  The
 * counter is thread-local: the only mutable state the library has, and it
 * touches nothing but the calling thread's allocations. */
#ifndef DENTSIM_ALLOC_H
#define DENTSIM_ALLOC_H

#include <stddef.h>

#include "dentsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

void *ds_malloc(size_t size);
void *ds_calloc(size_t n, size_t size);
void *ds_realloc(void *p, size_t size);
void ds_free(void *p); /* free(p); NULL is a no-op */

/* Large scratch buffers (the analysis's record window, segments and FFT
 * arrays): `bytes` uninitialised bytes aligned to 64 (FFTW's SIMD arrays
 * need 16 or 32), released with ds_large_free only (not free()); NULL if
 * out of memory (the failure hook counts it as one allocation).  From
 * DS_LARGE_HUGE_BYTES on, a buffer is a mapping of its own rounded up to
 * whole 2 MiB and aligned to 2 MiB, advised for transparent huge pages
 * (madvise MADV_HUGEPAGE) before its first touch: a buffer's first touch
 * is a page fault for each of its pages, and on the project's virtual
 * machine a 4 KiB fault cost 8.5 us against 0.2-1.8 us a 4 KiB for a whole
 * 2 MiB page (the upper figure for pages fresh from the host;
 * bench/README.md, "Page faults": runs of 1 s, whose buffers are 0.4 to
 * 1.5 MB, took 6 % less CPU with them).  From 256 KiB on the mapping holds
 * at most 2 MiB + 4 KiB more than the buffer's bytes.  Where
 * the kernel grants no huge pages the mapping faults 4 KiB pages as they
 * are touched, as malloc's would. */
#define DS_LARGE_HUGE_BYTES ((size_t)256 << 10)
void *ds_large_alloc(size_t bytes);
void ds_large_free(void *p); /* NULL is a no-op */

/* A path (or any text) of whatever length printf-formatted into a new
 * string *out (caller frees); DS_ERR_NOMEM with a message in err if out of
 * memory.  For file names built from a directory: no fixed buffer that
 * could cut them short. */
int ds_path_format(char **out, ds_error *err, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Fail the n-th allocation from now on this thread (0: never). */
void ds_alloc_fail_at(long n);
/* Allocations counted on this thread since the last ds_alloc_fail_at. */
long ds_alloc_count(void);
/* Count one allocation made outside ds_malloc (an FFTW array): true if the
 * hook says it must fail. */
int ds_alloc_should_fail(void);

#ifdef __cplusplus
}
#endif
#endif
