/* test_large_alloc.c — the large-buffer allocator (dentsim/alloc.h):
 * alignment, contents, the failure hook, and from DS_LARGE_HUGE_BYTES on a
 * mapping of its own on a 2 MiB boundary, whole 2 MiB pages long, advised
 * for transparent huge pages (the kernel's own account of the mapping,
 * /proc/self/smaps: its Size and the "hg" VmFlag of MADV_HUGEPAGE). */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "dentsim/alloc.h"

#if defined(__SANITIZE_ADDRESS__)
#define ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ASAN 1
#endif
#endif
#ifndef ASAN
#define ASAN 0
#endif

#define MIB ((size_t)1 << 20)

/* Size (bytes) and whether VmFlags has "hg" of the mapping holding p, from
 * /proc/self/smaps; false if not found. */
static bool smaps_of(const void *p, size_t *size, bool *hg)
{
    FILE *f = fopen("/proc/self/smaps", "r");
    if (!f)
        return false;
    char line[512];
    bool in = false, found = false;
    uintptr_t a = (uintptr_t)p;
    while (fgets(line, sizeof line, f)) {
        unsigned long lo, hi;
        unsigned long kb;
        if (sscanf(line, "%lx-%lx ", &lo, &hi) == 2 && strchr(line, '-') < strchr(line, ' ')) {
            in = a >= lo && a < hi;
            if (in) {
                *size = (size_t)(hi - lo);
                found = true;
            }
        } else if (in && sscanf(line, "Size: %lu kB", &kb) == 1) {
            *size = (size_t)kb * 1024;
        } else if (in && strncmp(line, "VmFlags:", 8) == 0) {
            *hg = strstr(line, " hg") != NULL;
            break;
        }
    }
    fclose(f);
    return found;
}

/* Every byte written and read back (sum of k mod 251 against its closed
 * form), 64-byte alignment. */
static void holds_its_bytes(size_t bytes)
{
    unsigned char *p = ds_large_alloc(bytes);
    char name[160];
    snprintf(name, sizeof name, "%zu bytes: allocated", bytes);
    if (!check_true(name, p != NULL))
        return;
    snprintf(name, sizeof name, "%zu bytes: 64-byte aligned", bytes);
    check_int(name, (long)((uintptr_t)p % 64), 0);
    for (size_t k = 0; k < bytes; k++)
        p[k] = (unsigned char)(k % 251);
    unsigned long long sum = 0, want;
    for (size_t k = 0; k < bytes; k++)
        sum += p[k];
    size_t full = bytes / 251, rest = bytes % 251;
    want = (unsigned long long)full * (250ull * 251ull / 2) +
           (rest ? (unsigned long long)rest * (rest - 1) / 2 : 0);
    snprintf(name, sizeof name, "%zu bytes: every byte holds what was written", bytes);
    check_true(name, sum == want);
    ds_large_free(p);
}

static void large_buffers_are_huge_page_mappings(void)
{
    const size_t sizes[] = {DS_LARGE_HUGE_BYTES, MIB, 2 * MIB, 2 * MIB + 1, 3072000};
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        size_t bytes = sizes[i], want = (bytes + 2 * MIB - 1) / (2 * MIB) * (2 * MIB);
        char *p = ds_large_alloc(bytes);
        char name[160];
        if (!check_true("a large buffer is allocated", p != NULL))
            continue;
        memset(p, 1, bytes);
        snprintf(name, sizeof name, "%zu bytes: data on a 2 MiB boundary", bytes);
        check_int(name, (long)((uintptr_t)p % (2 * MIB)), 0);
        size_t size = 0;
        bool hg = false;
        if (smaps_of(p, &size, &hg)) {
            snprintf(name, sizeof name, "%zu bytes: its mapping is whole 2 MiB pages", bytes);
            check_int(name, (long)size, (long)want);
            snprintf(name, sizeof name, "%zu bytes: advised for huge pages (VmFlags hg)", bytes);
            check_true(name, hg);
        }
        ds_large_free(p);
    }
}

int main(void)
{
    const size_t sizes[] = {1, 63, 64, 1000, DS_LARGE_HUGE_BYTES - 1, DS_LARGE_HUGE_BYTES,
                            2 * MIB, 2 * MIB + 1, 3072000};
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++)
        holds_its_bytes(sizes[i]);
    if (!ASAN) /* under ASan every buffer is a heap block for the leak checker */
        large_buffers_are_huge_page_mappings();
    ds_alloc_fail_at(1);
    check_true("the failure hook fails the next large buffer", ds_large_alloc(4 * MIB) == NULL);
    void *p = ds_large_alloc(4 * MIB);
    check_true("and only that one", p != NULL);
    ds_large_free(p);
    ds_alloc_fail_at(0);
    ds_large_free(NULL);
    check_true("ds_large_free(NULL) is a no-op", true);
    return check_summary();
}
