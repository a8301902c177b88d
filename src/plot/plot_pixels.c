/* plot_pixels.c — see plot_pixels.h. */
#define _DEFAULT_SOURCE /* mmap's MAP_ANONYMOUS, madvise, MADV_HUGEPAGE */
#include "plot_pixels.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dentsim/alloc.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

#define HUGE_BYTES ((size_t)2 << 20) /* a transparent huge page on x86-64 and arm64 */

#if defined(__linux__) && defined(MAP_ANONYMOUS)
/* A mapping of `len` bytes (a multiple of HUGE_BYTES) starting on a
 * HUGE_BYTES boundary: HUGE_BYTES more mapped, then the unaligned head and
 * the tail unmapped.  NULL if the mapping fails. */
static void *map_aligned(size_t len)
{
    size_t over = len + HUGE_BYTES;
    unsigned char *p = mmap(NULL, over, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED)
        return NULL;
    uintptr_t a = ((uintptr_t)p + HUGE_BYTES - 1) & ~(uintptr_t)(HUGE_BYTES - 1);
    size_t head = (size_t)(a - (uintptr_t)p), tail = over - head - len;
    if (head)
        munmap(p, head);
    if (tail)
        munmap((unsigned char *)a + len, tail);
    return (void *)a;
}

void *plot_pixels_alloc(size_t bytes, size_t *mapped)
{
    *mapped = 0;
    if (ds_alloc_should_fail() || bytes == 0 || bytes > SIZE_MAX / 2)
        return NULL;
    size_t len = (bytes + HUGE_BYTES - 1) / HUGE_BYTES * HUGE_BYTES;
    void *p = map_aligned(len);
    if (!p)
        return NULL;
#ifdef MADV_HUGEPAGE
    (void)madvise(p, len, MADV_HUGEPAGE); /* a hint: refused, 4 KiB pages remain */
#endif
    *mapped = len;
    return p; /* anonymous pages read as zero */
}

void plot_pixels_free(void *p, size_t mapped)
{
    if (p)
        munmap(p, mapped);
}
#else
void *plot_pixels_alloc(size_t bytes, size_t *mapped)
{
    *mapped = bytes;
    void *p = NULL;
    if (ds_alloc_should_fail() || posix_memalign(&p, 64, bytes ? bytes : 1) != 0)
        return NULL;
    return memset(p, 0, bytes);
}

void plot_pixels_free(void *p, size_t mapped)
{
    (void)mapped;
    free(p);
}
#endif
