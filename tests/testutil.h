/* Shared by the cmocka tests: read a deck from text, find cards, assert messages. */
#ifndef RFLEX_TESTUTIL_H
#define RFLEX_TESTUTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <sys/wait.h>

#include "rflex/deck.h"
#include "rflex/elem.h"
#include "rflex/model.h"

/* Read bulk-data text (no executive or case control). */
static inline rf_deck *bulk(const char *text)
{
    rf_read_opts o = {.bulk_only = 1};
    rf_deck *d = NULL;
    rf_deck_read_mem("t.bdf", text, strlen(text), &o, &d);
    assert_non_null(d);
    return d;
}

static inline rf_deck *bulk_opts(const char *text, rf_read_opts o)
{
    o.bulk_only = 1;
    rf_deck *d = NULL;
    rf_deck_read_mem("t.bdf", text, strlen(text), &o, &d);
    assert_non_null(d);
    return d;
}

static inline rf_deck *whole(const char *text)
{
    rf_deck *d = NULL;
    rf_deck_read_mem("t.bdf", text, strlen(text), NULL, &d);
    assert_non_null(d);
    return d;
}

/* The model of the deck's first subcase: the deck read without errors and the
 * model built (its messages printed when it is not); dg initialised by the
 * caller. */
static inline rf_model *model_ok(const rf_deck *d, rf_diags *dg)
{
    if (d->diags.nerr) rf_diags_print(&d->diags, stderr, RF_NOTE);
    assert_int_equal(d->diags.nerr, 0);
    rf_model *m = NULL;
    int rc = rf_model_build(d, 0, dg, &m);
    if (!rc) rc = rf_elem_check(m, dg);
    if (rc) rf_diags_print(dg, stderr, RF_NOTE);
    assert_int_equal(rc, 0);
    return m;
}

/* The model of bulk-data text, with its deck in *d. */
static inline rf_model *bulk_model(const char *text, rf_deck **d)
{
    *d = bulk(text);
    rf_diags dg;
    rf_diags_init(&dg, 100);
    rf_model *m = model_ok(*d, &dg);
    rf_diags_free(&dg);
    return m;
}

/* The n-th card of a type (0-based), or fail. */
static inline const rf_card *card(const rf_deck *d, int type, size_t nth)
{
    for (size_t j = 0; j < d->ncards; j++)
        if (d->cards[j].type == type && nth-- == 0) return &d->cards[j];
    fail_msg("no %s card number %zu", rf_card_name(type), nth);
    return NULL;
}

static inline void print_diags(const rf_deck *d)
{
    rf_diags_print(&d->diags, stderr, RF_NOTE);
}

/* The deck has no errors (prints them when it has). */
#define assert_clean(d)                                                                            \
    do {                                                                                           \
        if ((d)->diags.nerr) print_diags(d);                                                       \
        assert_int_equal((d)->diags.nerr, 0);                                                      \
    } while (0)

/* Some message contains the text (prints all of them when none does). */
#define assert_diag(d, text)                                                                       \
    do {                                                                                           \
        if (!rf_diags_find(&(d)->diags, text)) {                                                   \
            print_diags(d);                                                                        \
            fail_msg("no message contains: %s", text);                                             \
        }                                                                                          \
    } while (0)

#define assert_int_slot(c, s, v)                                                                   \
    do {                                                                                           \
        assert_int_equal(rf_card_kind(c, s), RF_INT);                                              \
        assert_int_equal(rf_card_int(c, s), v);                                                    \
    } while (0)
/* Reals read from decimal text are compared exactly: the reader rounds
 * correctly, so the double is the one the C compiler makes of the literal. */
#define assert_real_slot(c, s, v)                                                                  \
    do {                                                                                           \
        assert_int_equal(rf_card_kind(c, s), RF_REAL);                                             \
        assert_true(rf_card_real(c, s) == (v));                                                    \
    } while (0)
#define assert_str_slot(c, s, v)                                                                   \
    do {                                                                                           \
        char buf_[9];                                                                              \
        assert_int_equal(rf_card_kind(c, s), RF_STR);                                              \
        assert_string_equal(rf_card_str(c, s, buf_), v);                                           \
    } while (0)
#define assert_blank_slot(c, s) assert_int_equal(rf_card_kind(c, s), RF_BLANK)

/* The rflex binary the command-line tests call: RFLEX (make check sets it to
 * the sanitizer build), else build/rflex. */
static inline const char *rflex_bin(void)
{
    const char *b = getenv("RFLEX");
    return b ? b : "build/rflex";
}

/* Run a shell command; its standard output (and error, when the command
 * redirects it) into out; the exit status, -1 when it did not exit. */
static inline int run_cmd(const char *cmd, char *out, size_t cap)
{
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t n = fread(out, 1, cap - 1, p);
    out[n] = 0;
    int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

#endif
