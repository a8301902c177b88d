/* status.c — the error record and GSL's error handler (see dentsim/status.h). */
#include "dentsim/status.h"

#include <gsl/gsl_errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

int ds_error_set(ds_error *err, int status, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
        err->status = status;
    }
    return status;
}

int ds_error_prefix(ds_error *err, const char *fmt, ...)
{
    if (!err)
        return DS_ERR_INPUT;
    char head[DS_ERROR_MESSAGE_MAX];
    char old[DS_ERROR_MESSAGE_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(head, sizeof head, fmt, ap);
    va_end(ap);
    memcpy(old, err->message, sizeof old);
    /* Truncation is acceptable: the message is for people and stays bounded. */
    size_t n = strlen(head);
    if (n > sizeof err->message - 3)
        n = sizeof err->message - 3;
    memcpy(err->message, head, n);
    memcpy(err->message + n, ": ", 2);
    size_t room = sizeof err->message - n - 3;
    size_t m = strlen(old);
    if (m > room)
        m = room;
    memcpy(err->message + n + 2, old, m);
    err->message[n + 2 + m] = '\0';
    return err->status;
}

void ds_error_clear(ds_error *err)
{
    if (err) {
        err->status = DS_OK;
        err->message[0] = '\0';
    }
}

int ds_status_exit_code(int status)
{
    if (status == DS_OK)
        return 0;
    return status == DS_ERR_INPUT ? 2 : 1;
}

void ds_gsl_quiet(void)
{
    /* Always the same value: concurrent calls race benignly. */
    gsl_set_error_handler_off();
}
