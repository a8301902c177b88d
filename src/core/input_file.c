/* input_file.c — opening a user's input file with one set of refusals
 * (dentsim/input_file.h). */
#include "dentsim/input_file.h"
#include "dentsim/alloc.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int ds_input_open(const char *path, const char *label, const char *kind, uint64_t max_bytes,
                  int *fd, uint64_t *size, ds_error *err)
{
    *fd = -1;
    *size = 0;
    /* O_NONBLOCK: opening a FIFO must not wait for a writer */
    int f = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (f < 0)
        return ds_error_set(err, DS_ERR_INPUT, "cannot read %s: %s", label, strerror(errno));
    struct stat sb;
    int st = DS_OK;
    if (fstat(f, &sb) != 0)
        st = ds_error_set(err, DS_ERR_INPUT, "cannot read %s: %s", label, strerror(errno));
    else if (!S_ISREG(sb.st_mode))
        st = ds_error_set(err, DS_ERR_INPUT, "%s: not a regular file", label);
    else if ((uint64_t)sb.st_size > max_bytes)
        st = ds_error_set(err, DS_ERR_INPUT, "%s: %lld bytes, larger than the limit for %s (%llu MiB)",
                          label, (long long)sb.st_size, kind,
                          (unsigned long long)(max_bytes >> 20));
    else if (fcntl(f, F_SETFL, fcntl(f, F_GETFL) & ~O_NONBLOCK) != 0)
        st = ds_error_set(err, DS_ERR_INPUT, "cannot read %s: %s", label, strerror(errno));
    if (st) {
        close(f);
        return st;
    }
    *fd = f;
    *size = (uint64_t)sb.st_size;
    return DS_OK;
}

char *ds_input_read_text(const char *path, const char *kind, uint64_t max_bytes, int *st,
                         ds_error *err)
{
    int fd;
    uint64_t size;
    char *buf = NULL;
    *st = ds_input_open(path, path, kind, max_bytes, &fd, &size, err);
    if (*st)
        return NULL;
    if (!(buf = ds_malloc((size_t)size + 1)))
        *st = ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", path);
    else {
        size_t got = 0;
        ssize_t r = 1;
        while (got < (size_t)size &&
               ((r = read(fd, buf + got, (size_t)size - got)) > 0 || (r < 0 && errno == EINTR)))
            got += r > 0 ? (size_t)r : 0;
        if (r < 0) {
            *st = ds_error_set(err, DS_ERR_IO, "cannot read %s: %s", path, strerror(errno));
            free(buf);
            buf = NULL;
        } else
            buf[got] = '\0';
    }
    close(fd);
    return buf;
}
