/* libFuzzer target for the deck reader: any bytes must be read without a
 * crash, a hang or an out-of-bounds access, and whatever was read must
 * round-trip through the echo writer to the same records.
 * The first byte chooses the options (bulk only, tolerant, strict). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rflex/deck.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int same(const rf_deck *a, const rf_deck *b)
{
    if (a->ncards != b->ncards) return 0;
    for (size_t j = 0; j < a->ncards; j++) {
        const rf_card *x = &a->cards[j], *y = &b->cards[j];
        if (x->type != y->type) return 0;
        uint32_t n = x->n > y->n ? x->n : y->n;
        for (uint32_t s = 0; s < n; s++) {
            rf_kind k = rf_card_kind(x, s);
            if (k != rf_card_kind(y, s)) return 0;
            if (k != RF_BLANK && memcmp(&x->v[s], &y->v[s], sizeof x->v[s])) return 0;
        }
    }
    return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1) return 0;
    rf_read_opts o = {.bulk_only = data[0] & 1,
                      .tolerant = (data[0] >> 1) & 1,
                      .strict = (data[0] >> 2) & 1,
                      .no_include = 1};
    rf_deck *d = NULL;
    rf_deck_read_mem("fuzz.bdf", (const char *)data + 1, size - 1, &o, &d);
    if (!d) return 0;
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    if (fp) {
        if (rf_deck_write_bulk(d, fp)) abort(); /* every stored value can be written */
        fclose(fp);
        rf_read_opts ob = {.bulk_only = 1, .no_include = 1};
        rf_deck *e = NULL;
        rf_deck_read_mem("echo.bdf", buf, len, &ob, &e);
        if (e && !same(d, e)) abort(); /* the echo reads back to the same records */
        rf_deck_destroy(&e);
        free(buf);
    }
    rf_deck_destroy(&d);
    return 0;
}
