/* File-system helpers of the command-line outputs. */
#ifndef RFLEX_UTIL_FS_H
#define RFLEX_UTIL_FS_H

/* Make the directory dir and its missing parents, as mkdir -p: 0, or -1
 * with errno set (a path part that exists and is not a directory: ENOTDIR). */
int rf_mkdirs(const char *dir);

#endif
