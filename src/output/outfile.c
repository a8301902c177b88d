/* outfile.c — atomic output files (see dentsim/outfile.h). */
#include "dentsim/outfile.h"

#include <errno.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* A process-wide counter keeps temporary names unique across threads; it is
 * the only shared state here and is atomic. */
static atomic_uint tmp_counter;

void ds_outfile_tmpname(char *tmp, size_t n, const char *path)
{
    unsigned k = atomic_fetch_add(&tmp_counter, 1u);
    snprintf(tmp, n, "%s.tmp.%ld.%u", path, (long)getpid(), k);
}

int ds_outdir_check(const char *dir, ds_error *err)
{
    size_t n = strlen(dir);
    if (n > DS_OUTDIR_MAX)
        return ds_error_set(err, DS_ERR_INPUT,
                            "output directory name of %zu bytes: the limit is %d (file names "
                            "inside it must fit %d bytes)", n, DS_OUTDIR_MAX, DS_PATH_MAX - 1);
    return DS_OK;
}

int ds_outfile_open(ds_outfile *f, const char *path, ds_error *err)
{
    memset(f, 0, sizeof *f);
    if (strlen(path) >= sizeof f->path)
        return ds_error_set(err, DS_ERR_INPUT, "output path %s is longer than the %d-byte limit",
                            path, DS_PATH_MAX - 1);
    strcpy(f->path, path);
    ds_outfile_tmpname(f->tmp, sizeof f->tmp, path);
    f->fp = fopen(f->tmp, "w");
    if (!f->fp)
        return ds_error_set(err, DS_ERR_IO, "cannot write %s: %s", path, strerror(errno));
    /* Writes of DS_OUTFILE_BUFFER bytes instead of stdio's 4 KiB (the file
     * system's block; glibc ignores a size without a buffer): a write call
     * has a cost of its own, about 0.7 ms per MB written in 4 KiB calls here
     * (128 MiB: 0.12 s of system time in 4 KiB writes, 0.03 s in 64 KiB
     * ones; bench/README.md), and signal.csv is 3.3 MB a simulated second.
     * Beyond 64 KiB little is gained and glibc would map the buffer (fresh
     * pages for every file).  Without the memory, stdio's own buffer: so
     * plain malloc, not ds_malloc, whose failures the allocation test
     * expects to end the run (dentsim/alloc.h). */
    f->buf = malloc(DS_OUTFILE_BUFFER);
    if (f->buf && setvbuf(f->fp, f->buf, _IOFBF, DS_OUTFILE_BUFFER) != 0) {
        free(f->buf);
        f->buf = NULL;
    }
    return DS_OK;
}

int ds_outfile_rename(const char *tmp, const char *path, ds_error *err)
{
    if (rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        return ds_error_set(err, DS_ERR_IO, "cannot rename %s to %s: %s", tmp, path, strerror(e));
    }
    return DS_OK;
}

int ds_outfile_commit(ds_outfile *f, ds_error *err)
{
    if (!f->fp)
        return ds_error_set(err, DS_ERR_IO, "%s was not open", f->path);
    /* No fsync: rename after a complete write is atomic for every reader;
     * durability across power loss is asked for only where it matters
     * (the sweep's results file, which syncs itself). */
    errno = 0;
    int bad = fflush(f->fp) != 0 || ferror(f->fp);
    int e = errno ? errno : EIO; /* an earlier failed write leaves only ferror */
    if (fclose(f->fp) != 0) {
        if (!bad)
            e = errno;
        bad = 1;
    }
    f->fp = NULL;
    free(f->buf);
    f->buf = NULL;
    if (bad) {
        remove(f->tmp);
        return ds_error_set(err, DS_ERR_IO, "cannot write %s: %s", f->path, strerror(e));
    }
    return ds_outfile_rename(f->tmp, f->path, err);
}

void ds_outfile_abort(ds_outfile *f)
{
    if (f->fp) {
        fclose(f->fp);
        f->fp = NULL;
        remove(f->tmp);
    }
    free(f->buf);
    f->buf = NULL;
}

int ds_outfile_write_text(const char *path, const char *text, ds_error *err)
{
    ds_outfile f;
    int st = ds_outfile_open(&f, path, err);
    if (st)
        return st;
    if (fputs(text, f.fp) < 0) {
        int e = errno;
        ds_outfile_abort(&f);
        return ds_error_set(err, DS_ERR_IO, "cannot write %s: %s", path, strerror(e));
    }
    return ds_outfile_commit(&f, err);
}

int ds_mkdir_p(const char *dir, ds_error *err)
{
    char buf[DS_PATH_MAX];
    if (strlen(dir) >= sizeof buf)
        return ds_error_set(err, DS_ERR_INPUT, "directory %s is longer than the %d-byte limit",
                            dir, DS_PATH_MAX - 1);
    strcpy(buf, dir);
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/')
            continue;
        *p = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST)
            return ds_error_set(err, DS_ERR_IO, "cannot create %s: %s", buf, strerror(errno));
        *p = '/';
    }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST)
        return ds_error_set(err, DS_ERR_IO, "cannot create %s: %s", buf, strerror(errno));
    return DS_OK;
}
