/* dentsim/input_file.h — opening a file the user gave as input.
 *
 * Every reader of user files (configuration, recordings, a run's
 * summary.json) opens through here, so they refuse the same things the
 * same way: a path that is missing or unreadable, one that is not a
 * regular file (a FIFO or device such as /dev/zero, refused without
 * blocking: the open is O_NONBLOCK), and a file larger than the reader's
 * limit.  Each is bad input (DS_ERR_INPUT, exit status 2), with a message
 * that names the file.
 */
#ifndef DENTSIM_INPUT_FILE_H
#define DENTSIM_INPUT_FILE_H

#include <stdint.h>

#include "dentsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Open path for reading.  `label` is how messages name it ("x.mat",
 * "configuration file 'x.ini'"), `kind` what the limit is for ("a
 * recording"), max_bytes the limit.  DS_OK with *fd (O_CLOEXEC, blocking
 * reads) and *size, bytes; else DS_ERR_INPUT, *fd = -1, and one of
 *   "cannot read LABEL: <reason>"            (missing, unreadable)
 *   "LABEL: not a regular file"
 *   "LABEL: N bytes, larger than the limit for KIND (M MiB)". */
int ds_input_open(const char *path, const char *label, const char *kind, uint64_t max_bytes,
                  int *fd, uint64_t *size, ds_error *err);

/* The whole of path (opened as ds_input_open does, labelled by its path)
 * as a NUL-terminated string the caller frees; NULL with the status in *st
 * and the reason in err (ds_input_open's, out of memory, or "cannot read
 * PATH: <reason>"). */
char *ds_input_read_text(const char *path, const char *kind, uint64_t max_bytes, int *st,
                         ds_error *err);

#ifdef __cplusplus
}
#endif

#endif
