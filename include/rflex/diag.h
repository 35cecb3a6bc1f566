/* rflex diagnostics: located messages collected by every stage.
 *
 * A diagnostic is one line of text in the form that compilers and Lua use,
 *   deck.bdf:42: CBEAM 1001 field 4 (GA): expected an integer, got "1.5"
 * for errors, and with "warning: " or "note: " after the location for the
 * other severities. A stage collects all of its problems in one run (up to a
 * limit) and its caller decides to stop when rf_diags.nerr > 0.
 */
#ifndef RFLEX_DIAG_H
#define RFLEX_DIAG_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

typedef enum rf_severity {
    RF_NOTE = 0,    /* information: something accepted and ignored */
    RF_WARNING = 1, /* accepted, but the user should look at it */
    RF_ERROR = 2    /* the input cannot be used as written */
} rf_severity;

typedef struct rf_diag {
    rf_severity sev;
    uint32_t line; /* 1-based line of the problem, 0 when none applies */
    char *text;    /* owned: the whole message, location included */
} rf_diag;

typedef struct rf_diags {
    rf_diag *v;        /* owned: stored messages, in the order they were found */
    size_t n, cap;     /* stored count, capacity */
    size_t nerr;       /* errors found (stored or not) */
    size_t nwarn;      /* warnings found */
    size_t nnote;      /* notes found */
    size_t max_errors; /* errors beyond this are counted, not stored; 0 = no limit */
} rf_diags;

/* Default limit on stored errors: a deck with thousands of bad cards is
 * reported by its first hundred, as NASTRAN's IFP stops listing. */
#define RF_DIAG_MAX_ERRORS 100

void rf_diags_init(rf_diags *d, size_t max_errors);
void rf_diags_free(rf_diags *d);

/* Add one message. file may be NULL (no location); line 0 prints "file:". */
void rf_diag_add(rf_diags *d, rf_severity sev, const char *file, uint32_t line, const char *fmt,
                 ...) __attribute__((format(printf, 5, 6)));
void rf_diag_vadd(rf_diags *d, rf_severity sev, const char *file, uint32_t line, const char *fmt,
                  va_list ap);

/* Add the stored messages of from that to does not hold yet (the same
 * severity and text), in their order. */
void rf_diags_merge(rf_diags *to, const rf_diags *from);

/* Print every stored message, one per line, and a line saying how many
 * errors were not stored, if any. */
void rf_diags_print(const rf_diags *d, FILE *fp, rf_severity min_sev);

/* The first stored message that contains needle, or NULL (used by tests). */
const char *rf_diags_find(const rf_diags *d, const char *needle);

#endif
