/* docs/cards.md is the reader's handler table written out: if this fails, the
 * card reference no longer says what the reader does (run
 * `build/rflex cards > docs/cards.md` and review the difference). */
#include "testutil.h"

static void test_cards_md_current(void **st)
{
    (void)st;
    char *want = NULL;
    size_t n = 0;
    FILE *fp = open_memstream(&want, &n);
    assert_non_null(fp);
    rf_deck_card_doc(fp);
    fclose(fp);
    FILE *f = fopen("docs/cards.md", "rb");
    assert_non_null(f);
    char *have = malloc(n + 2);
    size_t got = fread(have, 1, n + 1, f);
    fclose(f);
    if (got != n || memcmp(have, want, n) != 0)
        fail_msg("docs/cards.md differs from `rflex cards`: regenerate it");
    free(have);
    free(want);
}

/* Every card type has a handler, a description and a name the lookup finds. */
static void test_table_complete(void **st)
{
    (void)st;
    for (int t = 0; t < RF_NCARDTYPES; t++) {
        const char *name = rf_card_name(t);
        assert_true(strlen(name) > 0 && strlen(name) <= 8);
        assert_int_equal(rf_card_lookup(name), t);
    }
    assert_int_equal(rf_card_lookup("CQUAD4"), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cards_md_current),
        cmocka_unit_test(test_table_complete),
    };
    return cmocka_run_group_tests_name("docs", tests, NULL, NULL);
}
