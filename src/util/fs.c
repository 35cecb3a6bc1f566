/* File-system helpers (see fs.h). */
#include "fs.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int make_one(const char *path)
{
    struct stat st;
    if (mkdir(path, 0777) == 0) return 0;
    if (errno != EEXIST) return -1;
    if (stat(path, &st) != 0) return -1;
    if (!S_ISDIR(st.st_mode)) {
        errno = ENOTDIR;
        return -1;
    }
    return 0;
}

int rf_mkdirs(const char *dir)
{
    size_t n = strlen(dir);
    if (n == 0) return 0;
    char *p = malloc(n + 1);
    if (!p) return -1;
    memcpy(p, dir, n + 1);
    int rc = 0;
    for (size_t i = 1; i <= n && !rc; i++)
        if (p[i] == '/' || p[i] == '\0') {
            if (p[i - 1] == '/') continue; /* a doubled slash */
            char c = p[i];
            p[i] = '\0';
            rc = make_one(p);
            p[i] = c;
        }
    free(p);
    return rc;
}
