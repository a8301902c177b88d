/* dentsim/outfile.h — output files written under a temporary name and renamed
 * into place when complete, so a reader never sees a half-written file and a
 * failed run leaves nothing behind.
 *
 *   ds_outfile f;
 *   if (ds_outfile_open(&f, "out/signal.csv", &err)) return err.status;
 *   fprintf(f.fp, ...);
 *   return ds_outfile_commit(&f, &err);   // or ds_outfile_abort(&f) on error
 */
#ifndef DENTSIM_OUTFILE_H
#define DENTSIM_OUTFILE_H

#include <stdio.h>
#include "dentsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The longest path of an output file, bytes with the NUL: ds_outfile_open
 * and ds_mkdir_p refuse a longer one, naming this limit. */
#define DS_PATH_MAX 1024
/* The longest output directory name a run or a sweep accepts (checked on
 * entry, so that every file name built inside it fits DS_PATH_MAX). */
#define DS_OUTDIR_MAX (DS_PATH_MAX - 64)

/* An output directory name no longer than DS_OUTDIR_MAX (DS_ERR_INPUT,
 * naming the limit, if it is longer). */
int ds_outdir_check(const char *dir, ds_error *err);

/* The stream buffer of an output file, bytes (outfile.c says why). */
#define DS_OUTFILE_BUFFER ((size_t)64 << 10)

typedef struct ds_outfile {
    FILE *fp;                  /* write here; NULL when closed */
    char *buf;                 /* fp's buffer, DS_OUTFILE_BUFFER bytes; owned, freed
                                  when fp is closed (NULL: stdio's own) */
    char path[DS_PATH_MAX];    /* final name */
    char tmp[DS_PATH_MAX + 64];/* temporary name in the same directory: path.tmp.PID.N */
} ds_outfile;

/* Open `path` for writing (the temporary file).  Returns DS_ERR_IO on failure. */
int ds_outfile_open(ds_outfile *f, const char *path, ds_error *err);
/* Flush, fsync, close and rename to the final name. On failure the
 * temporary file is removed. */
int ds_outfile_commit(ds_outfile *f, ds_error *err);
/* Close and remove the temporary file (no-op if not open). */
void ds_outfile_abort(ds_outfile *f);

/* Write a whole text buffer atomically to path. */
int ds_outfile_write_text(const char *path, const char *text, ds_error *err);

/* Temporary name for a file that a library (matio, PLplot) writes by name
 * itself: fills tmp (size n) with path.tmp.PID.N; then ds_outfile_rename(). */
void ds_outfile_tmpname(char *tmp, size_t n, const char *path);
int ds_outfile_rename(const char *tmp, const char *path, ds_error *err);

/* Create directory `dir` (and parents) if missing. */
int ds_mkdir_p(const char *dir, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
