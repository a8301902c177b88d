/* dentsim/recording.h — a vibration signal loaded from a file.
 *
 * Three sources are recognised by ds_recording_read:
 *  - a directory written by `dentsim run`: DIR/signal.csv (header
 *    t,x,y,ax,ay[,px,py,sensor]) and DIR/summary.json ("sample_rate" in Hz,
 *    "config" with operation.speed in rad/s and output.channel, and
 *    "frequencies" {shaft_hz, ftf_hz, bpfo_hz, bpfi_hz, bsf_hz});
 *  - a MATLAB file (.mat, v5 or v7.3, read by matio).  Case Western Reserve
 *    University files are recognised by their variable names XNNN_DE_time,
 *    XNNN_FE_time, XNNN_BA_time (the channel) and XNNNRPM (shaft speed, rpm);
 *    their sample rate follows the file name (12k_*: 12 kHz; 48k_* and the
 *    baseline normal_*: 48 kHz).  Other files: a scalar variable fs (Hz) if
 *    present, the variable `ax` if present, else the first numeric vector;
 *  - a CSV file with a header row: a column by name (default: the first
 *    column that is not t or time); the sample rate from a t/time column if
 *    there is one.
 * An explicit sample rate always overrides the file's.
 *
 * Limits (hostile or damaged files): a recording file is a regular file of
 * at most DS_RECORDING_MAX_MIB MiB (a FIFO or device such as /dev/zero is
 * refused) and a signal has at most DS_RECORDING_MAX_SAMPLES samples.  A
 * MATLAB file must carry the 128-byte MAT-file header of v5 or v7.3 (v4
 * files are not read).  A v5 file's structure is checked before matio
 * reads it: every variable's declared size must fit in the bytes the file
 * holds, so a truncated file is an error, never a short or padded signal.
 * matio (and HDF5 for v7.3) then runs in a child process limited to 2 GiB
 * and 5 s plus 1 s per 8 MiB of file, so
 * a crash or runaway allocation there is the error "FILE: not a readable
 * MATLAB file (...)".
 */
#ifndef DENTSIM_RECORDING_H
#define DENTSIM_RECORDING_H

#include <stdbool.h>
#include <stddef.h>

#include "dentsim/bearing.h"
#include "dentsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DS_RECORDING_MAX_MIB 256
#define DS_RECORDING_MAX_BYTES ((unsigned long long)DS_RECORDING_MAX_MIB << 20)
/* The largest run directory's summary.json read, bytes (its reader here and
 * `dentsim fit`'s configuration from it). */
#define DS_SUMMARY_MAX_BYTES (16ull << 20)
#define DS_RECORDING_MAX_SAMPLES ((size_t)1 << 25) /* 33.5 M: 11.6 min at 48 kHz */
#define DS_RECORDING_MAX_RATE 1e12 /* Hz: a CSV time column's step is >= 1 ps */

typedef struct ds_recording {
    double *x;              /* samples, signal units (g for CWRU, m/s^2 for dentsim); owned */
    size_t n;               /* number of samples */
    double fs;              /* sample rate, Hz (> 0 after a successful read) */
    double shaft_speed;     /* shaft angular speed, rad/s; 0 if the file does not say */
    bool have_frequencies;  /* `freqs` came from the file (dentsim summary.json) */
    ds_frequencies freqs;   /* Hz, valid if have_frequencies */
    char name[128];         /* variable or column name */
    char units[16];         /* "g", "m/s^2" or "" if unknown */
    char source[1024];      /* the path read */
} ds_recording;

typedef struct ds_recording_options {
    const char *var;     /* variable or column name; NULL: automatic */
    const char *channel; /* CWRU channel "DE", "FE" or "BA" (default DE); for a
                            dentsim directory a column name (default: its
                            output.channel); NULL: default */
    double fs;           /* sample rate, Hz; 0: from the file */
} ds_recording_options;

/* Read the recording at path into rec (opt may be NULL).  On success rec
 * owns rec->x (ds_recording_free); on failure rec is empty and err says what
 * was missing and what is accepted (DS_ERR_INPUT for a missing variable or
 * unknown sample rate, DS_ERR_IO for an unreadable file). */
int ds_recording_read(ds_recording *rec, const char *path, const ds_recording_options *opt,
                      ds_error *err);

/* The three readers ds_recording_read dispatches to. */
int ds_recording_read_csv(ds_recording *rec, const char *path, const ds_recording_options *opt,
                          ds_error *err);
int ds_recording_read_mat(ds_recording *rec, const char *path, const ds_recording_options *opt,
                          ds_error *err);
int ds_recording_read_dir(ds_recording *rec, const char *dir, const ds_recording_options *opt,
                          ds_error *err);

/* Free rec->x and empty rec; NULL is a no-op. */
void ds_recording_free(ds_recording *rec);

#ifdef __cplusplus
}
#endif
#endif
