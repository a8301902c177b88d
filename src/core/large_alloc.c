/* large_alloc.c — the library's allocator of large scratch buffers (see
 * dentsim/alloc.h): from DS_LARGE_HUGE_BYTES on, mappings of their own
 * whose data start on a 2 MiB boundary, advised for transparent huge
 * pages; 64-byte aligned heap blocks below.
 *
 * Layout: the header sits in the DS_LARGE_ALIGN bytes just before the
 * caller's pointer, which is aligned to DS_LARGE_ALIGN (FFTW's SIMD
 * codelets need 16 or 32).  Invariant: header.map_len == 0 <=>
 * header.release came from aligned_alloc; else [release, release +
 * map_len) is one anonymous mapping: one ordinary page holding the header,
 * then the data, a whole number of 2 MiB pages from a 2 MiB boundary (so a
 * buffer of exactly 2^k MiB needs no extra huge page for its header). */
#define _DEFAULT_SOURCE /* mmap flags, madvise, MADV_HUGEPAGE */
#include "dentsim/alloc.h"

#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

/* Under AddressSanitizer every buffer is a heap block, so that its leak
 * checker (tests/test_alloc_failure.c) sees them all. */
#if defined(__SANITIZE_ADDRESS__)
#define DS_LARGE_MAPPED 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DS_LARGE_MAPPED 0
#endif
#endif
#if !defined(DS_LARGE_MAPPED) && defined(MAP_ANONYMOUS) && defined(MADV_HUGEPAGE)
#define DS_LARGE_MAPPED 1
#endif
#ifndef DS_LARGE_MAPPED
#define DS_LARGE_MAPPED 0
#endif

#define DS_LARGE_ALIGN ((size_t)64)
#define DS_HUGE_PAGE_BYTES ((size_t)2 << 20)

typedef struct large_header {
    void *release;  /* what to give back */
    size_t map_len; /* bytes mapped at release; 0: aligned_alloc */
} large_header;

_Static_assert(sizeof(large_header) <= DS_LARGE_ALIGN, "the header fits its slot");

static size_t round_up(size_t n, size_t to) { return (n + to - 1) / to * to; }

/* The caller's pointer `data`, its header filled in. */
static void *with_header(char *data, void *release, size_t map_len)
{
    large_header *h = (large_header *)(data - DS_LARGE_ALIGN);
    h->release = release;
    h->map_len = map_len;
    return data;
}

static void *heap_block(size_t bytes)
{
    char *p = aligned_alloc(DS_LARGE_ALIGN, round_up(bytes, DS_LARGE_ALIGN) + DS_LARGE_ALIGN);
    return p ? with_header(p + DS_LARGE_ALIGN, p, 0) : NULL;
}

#if DS_LARGE_MAPPED
/* The mapping of the file comment, advised before any touch: mapped 2 MiB
 * wider than needed, the unaligned ends unmapped.  NULL if the kernel
 * refuses (the caller falls back on the heap). */
static void *huge_block(size_t bytes)
{
    long pg = sysconf(_SC_PAGESIZE);
    size_t page = pg > 0 ? (size_t)pg : 4096;
    size_t len = round_up(bytes, DS_HUGE_PAGE_BYTES);
    size_t wide = len + page + DS_HUGE_PAGE_BYTES;
    if (len < bytes || wide < len || page < DS_LARGE_ALIGN)
        return NULL;
    char *p = mmap(NULL, wide, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED)
        return NULL;
    char *data = (char *)round_up((uintptr_t)p + page, DS_HUGE_PAGE_BYTES);
    char *start = data - page;
    size_t head = (size_t)(start - p), tail = wide - head - page - len;
    if (head)
        (void)munmap(p, head);
    if (tail)
        (void)munmap(data + len, tail);
    (void)madvise(data, len, MADV_HUGEPAGE); /* a hint: the kernel may ignore it */
    return with_header(data, start, page + len);
}
#else
static void *huge_block(size_t bytes)
{
    (void)bytes;
    return NULL;
}
#endif

void *ds_large_alloc(size_t bytes)
{
    if (ds_alloc_should_fail() || bytes > SIZE_MAX / 2)
        return NULL;
    void *p = bytes >= DS_LARGE_HUGE_BYTES ? huge_block(bytes) : NULL;
    return p ? p : heap_block(bytes);
}

void ds_large_free(void *p)
{
    if (!p)
        return;
    const large_header *h = (const large_header *)((char *)p - DS_LARGE_ALIGN);
#if DS_LARGE_MAPPED
    if (h->map_len) {
        (void)munmap(h->release, h->map_len);
        return;
    }
#endif
    free(h->release);
}
