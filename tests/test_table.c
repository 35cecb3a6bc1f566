/* TABLED1-4 evaluation against the rules NASTRAN's manuals give and against
 * functions the interpolation reproduces exactly (a line on LINEAR axes, a
 * power law on LOG/LOG, an exponential on LINEAR/LOG, a polynomial for
 * TABLED4). A failure means a time-dependent load or a lift table would be
 * read at another value than NASTRAN reads it. */
#include <math.h>

#include "../src/model/model_impl.h" /* rf_table_build: the model build's table reader */
#include "testutil.h"

/* The table of the first TABLEDi card of a bulk text. */
static void table_of(const char *text, rf_table *t)
{
    rf_deck *d = bulk(text);
    assert_clean(d);
    assert_true(d->ncards >= 1);
    assert_int_equal(rf_table_build(&d->cards[0], t), 0);
    rf_deck_destroy(&d);
}

/* values are exact decimal arithmetic on few terms: 1e-14 covers round-off */
static void near(double got, double want)
{
    if (!(fabs(got - want) <= 1e-14 * fmax(1.0, fabs(want))))
        fail_msg("got %.17g, expected %.17g", got, want);
}

static void test_tabled1_linear(void **st)
{
    (void)st;
    rf_table t;
    /* 0 -> 0, 1 -> 2, a jump at 2 from 2 to 6, 3 -> 6, a SKIP pair */
    table_of("TABLED1,7\n,0.,0.,1.,2.,SKIP,SKIP,2.,2.\n,2.,6.,3.,6.,ENDT\n", &t);
    assert_int_equal(t.n, 5);
    near(rf_table_eval(&t, 0.5), 1.0);
    near(rf_table_eval(&t, 1.5), 2.0);
    near(rf_table_eval(&t, 2.0), 4.0);   /* at the jump: the average */
    near(rf_table_eval(&t, 2.5), 6.0);   /* after it: the right branch */
    near(rf_table_eval(&t, -1.0), -2.0); /* before: the line of the first two points */
    near(rf_table_eval(&t, 4.0), 6.0);   /* after: of the last two (flat) */
    rf_table_free(&t);
    /* a descending table reads the same */
    table_of("TABLED1,8\n,3.,6.,2.,6.,2.,2.,1.,2.\n,0.,0.,ENDT\n", &t);
    near(rf_table_eval(&t, 0.5), 1.0);
    near(rf_table_eval(&t, 2.0), 4.0);
    near(rf_table_eval(&t, 2.5), 6.0);
    near(rf_table_eval(&t, 1.5), 2.0);
    rf_table_free(&t);
}

/* rf_table_lerp's weights give rf_table_eval's value to the last bit inside
 * the table and outside it, and refuse a jump, LOG axes and other kinds */
static void test_tabled1_lerp(void **st)
{
    (void)st;
    rf_table t;
    table_of("TABLED1,7\n,0.,0.,1.,2.,2.,2.,2.,6.\n,3.,6.5,ENDT\n", &t);
    size_t lo;
    double s;
    assert_int_equal(rf_table_lerp(&t, 2.0, &lo, &s), -1); /* the jump */
    for (double x = -1.25; x < 4.5; x += 0.0625) {         /* exact in binary: x meets 1, 2 and 3 */
        if (x == 2.0) continue;
        assert_int_equal(rf_table_lerp(&t, x, &lo, &s), 0);
        double y = (1 - s) * t.y[lo] + s * t.y[lo + 1];
        if (y != rf_table_eval(&t, x))
            fail_msg("x %g: %.17g against %.17g", x, y, rf_table_eval(&t, x));
    }
    rf_table_free(&t);
    table_of("TABLED1,1,LOG,LOG\n,1.,3.,10.,300.,ENDT\n", &t);
    assert_int_equal(rf_table_lerp(&t, 2.0, &lo, &s), -1);
    rf_table_free(&t);
    table_of("TABLED2,4,10.\n,0.,0.,1.,2.,ENDT\n", &t);
    assert_int_equal(rf_table_lerp(&t, 10.5, &lo, &s), -1);
    rf_table_free(&t);
}

/* LOG/LOG interpolation is exact for a power law (y = 3 x^2, also when
 * extrapolated), LINEAR/LOG for an exponential (y = 2 e^(0.5 x)),
 * LOG/LINEAR for a logarithm (y = ln x) */
static void test_tabled1_log_axes(void **st)
{
    (void)st;
    rf_table t;
    table_of("TABLED1,1,LOG,LOG\n,1.,3.,10.,300.,100.,30000.,ENDT\n", &t);
    for (double x = 0.5; x < 300; x *= 1.7)
        assert_true(fabs(rf_table_eval(&t, x) - 3 * x * x) < 1e-12 * 3 * x * x);
    rf_table_free(&t);
    table_of("TABLED1,2,LINEAR,LOG\n,0.,2.,4.,14.7781121978613,ENDT\n", &t);
    for (double x = -1; x < 6; x += 0.37)
        assert_true(fabs(rf_table_eval(&t, x) - 2 * exp(0.5 * x)) < 1e-12 * 2 * exp(0.5 * x));
    rf_table_free(&t);
    table_of("TABLED1,3,LOG,LINEAR\n,1.,0.,10.,2.302585092994046,ENDT\n", &t);
    for (double x = 0.3; x < 50; x *= 1.9)
        assert_true(fabs(rf_table_eval(&t, x) - log(x)) < 1e-12 * fmax(1.0, fabs(log(x))));
    rf_table_free(&t);
}

/* TABLED2 y = table(x - X1); TABLED3 y = table((x - X1)/X2); TABLED4
 * sum A_i ((x - X1)/X2)^i with x clamped to [X3, X4] */
static void test_tabled234(void **st)
{
    (void)st;
    rf_table t;
    table_of("TABLED2,4,10.\n,0.,0.,1.,2.,ENDT\n", &t);
    near(rf_table_eval(&t, 10.5), 1.0);
    near(rf_table_eval(&t, 9.0), -2.0);
    rf_table_free(&t);
    table_of("TABLED3,5,10.,2.\n,0.,0.,1.,2.,ENDT\n", &t);
    near(rf_table_eval(&t, 11.0), 1.0);
    near(rf_table_eval(&t, 14.0), 4.0);
    rf_table_free(&t);
    /* 1 + 2 r + 3 r^2, r = (x - 1)/2, on [0, 5] */
    table_of("TABLED4,6,1.,2.,0.,5.\n,1.,2.,3.,ENDT\n", &t);
    near(rf_table_eval(&t, 3.0), 6.0);
    near(rf_table_eval(&t, 5.0), 17.0);
    near(rf_table_eval(&t, 9.0), 17.0);  /* clamped at X4 */
    near(rf_table_eval(&t, -4.0), 0.75); /* clamped at X3: r = -0.5 */
    rf_table_free(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tabled1_linear),
        cmocka_unit_test(test_tabled1_lerp),
        cmocka_unit_test(test_tabled1_log_axes),
        cmocka_unit_test(test_tabled234),
    };
    return cmocka_run_group_tests_name("table", tests, NULL, NULL);
}
