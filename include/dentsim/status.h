/* dentsim/status.h — status codes and the error record every fallible call fills.
 *
 * Every library function that can fail returns an int status (DS_OK on
 * success) and, when given a non-NULL ds_error, writes one human-readable
 * sentence into it that says what went wrong, where (file:line, key,
 * simulated time) and what is accepted.  The CLI maps statuses to exit codes:
 * DS_ERR_INPUT → 2 (bad input: nothing was computed or written), every other
 * failure → 1.
 *
 * The library has no mutable global state: GSL's abort-on-error handler is
 * switched off once by ds_gsl_quiet() (idempotent, thread-safe in effect as
 * it always stores the same value) and GSL status codes are translated here.
 */
#ifndef DENTSIM_STATUS_H
#define DENTSIM_STATUS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

enum {
    DS_OK = 0,
    DS_ERR_INPUT = 1,   /* bad configuration or arguments: exit status 2 */
    DS_ERR_NUMERIC = 2, /* integrator failure, non-finite state, no convergence */
    DS_ERR_IO = 3,      /* a file could not be read or written */
    DS_ERR_NOMEM = 4,   /* allocation failed */
    DS_ERR_INTERRUPTED = 5 /* the caller asked the computation to stop */
};

#define DS_ERROR_MESSAGE_MAX 1024

/* The error record.  `status` repeats the returned code; `message` is one
 * sentence without a trailing newline, empty when status is DS_OK. */
typedef struct ds_error {
    int status;
    char message[DS_ERROR_MESSAGE_MAX];
} ds_error;

/* Fill `err` (may be NULL) with a printf-formatted message; returns status so
 * that callers can write `return ds_error_set(err, DS_ERR_INPUT, ...)`. */
int ds_error_set(ds_error *err, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Prefix an existing message: "context: old message". Returns err->status. */
int ds_error_prefix(ds_error *err, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* Reset to DS_OK with an empty message. */
void ds_error_clear(ds_error *err);

/* Process exit status for a library status: 0, 2 for DS_ERR_INPUT, else 1. */
int ds_status_exit_code(int status);

/* Switch GSL's default error handler (which aborts) off.  Called by every
 * library entry point that uses GSL; safe to call repeatedly. */
void ds_gsl_quiet(void);

#ifdef __cplusplus
}
#endif
#endif
