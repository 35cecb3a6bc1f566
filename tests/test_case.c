/* Case control and executive control: subcases and their defaults, SETs,
 * selections, output requests. A failure means a subcase would run with
 * other loads, steps or outputs than the deck asks for. */
#include "testutil.h"

static const rf_set *set_of(const rf_deck *d, int id)
{
    for (size_t j = 0; j < d->cc.nsets; j++)
        if (d->cc.sets[j].id == id) return &d->cc.sets[j];
    fail_msg("no SET %d", id);
    return NULL;
}

static int in_set(const rf_set *s, int64_t v)
{
    for (size_t j = 0; j < s->nr; j++)
        if (v >= s->r[j].lo && v <= s->r[j].hi) return 1;
    return 0;
}

static void test_subcases(void **st)
{
    (void)st;
    const char *text = "SOL 129\nCEND\n"
                       "TITLE = ROCKET\n"
                       "SPC = 1\n"
                       "TSTEPNL = 10\n"
                       "DISP(SORT2,PUNCH) = ALL\n"
                       "SET 5 = 1, 2, 10 THRU 20 EXCEPT 15, 16, 30\n"
                       "SUBCASE 1\n"
                       "  LABEL = BOOST\n"
                       "  DLOAD = 100\n"
                       "  NONLINEAR = 7\n"
                       "  TFL = 3, 4\n"
                       "  IC = 9\n"
                       "SUBCASE 2\n"
                       "  TSTEP = 11\n"
                       "  TSTEPNL = 20\n"
                       "  VELO(PRINT) = 5\n"
                       "  ACCE = NONE\n"
                       "  SPCF = ALL\n"
                       "  ELFORCE = ALL\n"
                       "  STRESS(PLOT) = 5\n"
                       "  METH = 2\n"
                       "  NLPARM = 3\n"
                       "  OLOAD = ALL\n"
                       "BEGIN BULK\nENDDATA\n";
    rf_deck *d = whole(text);
    assert_clean(d);
    assert_int_equal(d->cc.nsub, 2);
    const rf_subcase *a = &d->cc.sub[0], *b = &d->cc.sub[1];
    /* defaults above the first SUBCASE reach both */
    assert_int_equal(a->sel[RF_SEL_SPC], 1);
    assert_int_equal(b->sel[RF_SEL_SPC], 1);
    assert_string_equal(a->title, "ROCKET");
    assert_string_equal(b->title, "ROCKET");
    assert_int_equal(a->sel[RF_SEL_TSTEPNL], 10);
    assert_int_equal(b->sel[RF_SEL_TSTEPNL], 20); /* overridden */
    assert_int_equal(b->sel[RF_SEL_TSTEP], 11);   /* TSTEP is not TSTEPNL */
    assert_string_equal(a->label, "BOOST");
    assert_string_equal(b->label, "");
    assert_int_equal(a->sel[RF_SEL_DLOAD], 100);
    assert_int_equal(b->sel[RF_SEL_DLOAD], 0);
    assert_int_equal(a->sel[RF_SEL_NONLINEAR], 7);
    assert_int_equal(a->sel[RF_SEL_IC], 9);
    assert_int_equal(a->ntfl, 2);
    assert_int_equal(a->tfl[1], 4);
    assert_int_equal(b->ntfl, 0);
    assert_int_equal(b->sel[RF_SEL_METHOD], 2);
    assert_int_equal(b->sel[RF_SEL_NLPARM], 3);
    /* output requests with their options */
    const rf_outreq *o = &a->out[RF_OUT_DISPLACEMENT];
    assert_true(o->given);
    assert_int_equal(o->sort, 2);
    assert_int_equal(o->media, RF_OUT_PUNCH);
    assert_int_equal(o->set, RF_OUT_ALL);
    assert_int_equal(b->out[RF_OUT_VELOCITY].set, 5);
    assert_int_equal(b->out[RF_OUT_ACCELERATION].set, RF_OUT_NONE);
    assert_true(b->out[RF_OUT_ACCELERATION].given);
    assert_int_equal(b->out[RF_OUT_SPCFORCES].set, RF_OUT_ALL);
    assert_true(b->out[RF_OUT_FORCE].given);
    assert_int_equal(b->out[RF_OUT_STRESS].media, RF_OUT_PLOT);
    assert_true(b->out[RF_OUT_OLOAD].given);
    assert_false(a->out[RF_OUT_VELOCITY].given);
    /* SET 5 = 1, 2, 10 THRU 20 EXCEPT 15, 16, 30 */
    const rf_set *s = set_of(d, 5);
    int64_t yes[] = {1, 2, 10, 14, 17, 20, 30}, no[] = {3, 9, 15, 16, 21, 29, 31};
    for (size_t k = 0; k < 7; k++) {
        if (!in_set(s, yes[k])) fail_msg("%lld should be in SET 5", (long long)yes[k]);
        if (in_set(s, no[k])) fail_msg("%lld should not be in SET 5", (long long)no[k]);
    }
    rf_deck_destroy(&d);
}

static void test_set_continuation_and_errors(void **st)
{
    (void)st;
    const char *text = "SOL 101\nCEND\nSET 1 = 1, 2,\n   3 THRU 5,\n   9\nSUBCASE 1\nDISP = 1\n"
                       "SUBCASE 2\nDISP = 77\nSUBCASE 2\nBOGUS = 4\nBEGIN BULK\nENDDATA\n";
    rf_deck *d = whole(text);
    const rf_set *s = set_of(d, 1);
    assert_true(in_set(s, 4) && in_set(s, 9) && !in_set(s, 6));
    assert_diag(d, "t.bdf:8: SUBCASE 2: output request refers to SET 77, which is not defined");
    assert_diag(d, "t.bdf:10: SUBCASE 2: subcase IDs must increase (after 2)");
    assert_diag(d, "t.bdf:11: warning: case control command BOGUS is not used by rflex; ignored");
    rf_deck_destroy(&d);
}

static void test_no_subcase(void **st)
{
    (void)st;
    rf_deck *d = whole("SOL SESTATIC\nCEND\nLOAD = 3\nBEGIN BULK\nENDDATA\n");
    assert_clean(d);
    assert_int_equal(d->sol, 101);
    assert_int_equal(d->cc.nsub, 1); /* the implicit subcase 1 */
    assert_int_equal(d->cc.sub[0].id, 1);
    assert_int_equal(d->cc.sub[0].sel[RF_SEL_LOAD], 3);
    rf_deck_destroy(&d);
    d = whole("SOL FOO\nCEND\nBEGIN BULK\nENDDATA\n");
    assert_diag(d, "t.bdf:1: SOL: unknown solution \"FOO\"");
    rf_deck_destroy(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_subcases),
        cmocka_unit_test(test_set_continuation_and_errors),
        cmocka_unit_test(test_no_subcase),
    };
    return cmocka_run_group_tests_name("case", tests, NULL, NULL);
}
