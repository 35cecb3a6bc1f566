/* NASTRAN number reading and writing. If these fail, a deck value is read as
 * something other than what NASTRAN reads, or the echo does not read back. */
#include <math.h>

#include "testutil.h"

static rf_numform parse(const char *s, int64_t *i, double *r)
{
    return rf_num_parse(s, strlen(s), i, r);
}

static void real_is(const char *s, double want)
{
    int64_t i;
    double r = -12345.0;
    rf_numform f = parse(s, &i, &r);
    if (f != RF_NUM_REAL) fail_msg("\"%s\": form %d, expected a real", s, f);
    if (r != want) fail_msg("\"%s\" read as %.17g, expected %.17g", s, r, want);
}

/* Every real form of the NASTRAN manuals, exactly as the C compiler reads the
 * same decimal (both round correctly). */
static void test_real_forms(void **st)
{
    (void)st;
    real_is("1.", 1.0);
    real_is(".5", 0.5);
    real_is("-.5E2", -50.0);
    real_is("7.E+6", 7.0e6);
    real_is("1.-3", 1.0e-3);
    real_is("-9.31-4", -9.31e-4);
    real_is("2.0261+7", 2.0261e7);
    real_is("1.D-3", 1.0e-3);
    real_is("1.d-3", 1.0e-3);
    real_is("7.0", 7.0);
    real_is(".7E1", 7.0);
    real_is("0.7+1", 7.0);
    real_is(".70+1", 7.0);
    real_is("70.-1", 7.0);
    real_is("70.0E-1", 7.0);
    real_is("+3.5", 3.5);
    real_is("-0.", -0.0);
    real_is("1.5e-300", 1.5e-300);
    real_is("0.1", 0.1);
    /* more than 15 significant digits goes through strtod: still exact */
    real_is("3.14159265358979323846", 3.14159265358979323846);
    real_is("123456789012345678901234.", 123456789012345678901234.0);
    real_is("1.7976931348623157+308", 1.7976931348623157e308);
}

static void test_integers_and_others(void **st)
{
    (void)st;
    int64_t i = 0;
    double r;
    assert_int_equal(parse("42", &i, &r), RF_NUM_INT);
    assert_int_equal(i, 42);
    assert_int_equal(parse("-7", &i, &r), RF_NUM_INT);
    assert_int_equal(i, -7);
    assert_int_equal(parse("+2147483647", &i, &r), RF_NUM_INT);
    assert_int_equal(i, 2147483647);
    assert_int_equal(parse("-2147483648", &i, &r), RF_NUM_INT);
    /* beyond NASTRAN's 32-bit integers */
    assert_int_equal(parse("2147483648", &i, &r), RF_NUM_BAD);
    assert_int_equal(parse("99999999999999999999", &i, &r), RF_NUM_BAD);
    /* no decimal point: no real in strict NASTRAN */
    assert_int_equal(parse("1+5", &i, &r), RF_NUM_NOPOINT);
    assert_true(r == 1e5);
    assert_int_equal(parse("1E5", &i, &r), RF_NUM_NOPOINT);
    assert_int_equal(parse("", &i, &r), RF_NUM_BLANK);
    assert_int_equal(parse("THRU", &i, &r), RF_NUM_STR);
    const char *bad[] = {"1.2.3", "--1", "1.E", "1.E+", "+",       ".",         "1.5x",
                         "1..",   "E5",  "1-",  "1.-",  "5.5E5.5", "1.5E99999", "1.+400"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        rf_numform f = parse(bad[k], &i, &r);
        if (f != RF_NUM_BAD && !(bad[k][0] == 'E' && f == RF_NUM_STR))
            fail_msg("\"%s\" should be unreadable, got form %d", bad[k], f);
    }
}

/* Correct rounding on many random decimal strings, against glibc strtod. */
static void test_rounding_random(void **st)
{
    (void)st;
    uint64_t x = 88172645463325252ull;
    for (int k = 0; k < 200000; k++) {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        int ndig = 1 + (int)(x % 19), e = (int)((x >> 8) % 80) - 40, dot = (int)((x >> 16) % ndig);
        char m[40], s[64], c[64];
        int n = 0;
        uint64_t y = x;
        for (int j = 0; j < ndig; j++) {
            if (j == dot) m[n++] = '.';
            m[n++] = (char)('0' + y % 10);
            y /= 10;
        }
        m[n] = 0;
        snprintf(s, sizeof s, "%s%+d", m, e);  /* NASTRAN bare-sign exponent */
        snprintf(c, sizeof c, "%se%+d", m, e); /* the C form */
        int64_t i;
        double r;
        assert_int_equal(parse(s, &i, &r), RF_NUM_REAL);
        double want = strtod(c, NULL);
        if (r != want) fail_msg("\"%s\" read as %.17g, strtod(\"%s\") = %.17g", s, r, c, want);
    }
}

/* Writing: shortest form, reads back bit for bit, fits the field. */
static void test_format_round_trip(void **st)
{
    (void)st;
    char out[32];
    assert_int_equal(rf_num_format(28000.0, out, 16), 6);
    assert_string_equal(out, "28000.");
    rf_num_format(1.5, out, 16);
    assert_string_equal(out, "1.5");
    rf_num_format(0.0, out, 16);
    assert_string_equal(out, "0.");
    rf_num_format(1.5e-7, out, 16);
    assert_string_equal(out, "1.5E-7");
    rf_num_format(-2.0261e7, out, 16);
    assert_string_equal(out, "-20261000.");
    assert_int_equal(rf_num_format(NAN, out, 16), 0);
    assert_int_equal(rf_num_format(INFINITY, out, 16), 0);
    /* 17 significant digits do not fit 16 columns with sign and exponent */
    assert_int_equal(rf_num_format(-1.2345678901234567e-300, out, 16), 0);
    assert_true(rf_num_format(-1.2345678901234567e-300, out, 32) > 0);

    uint64_t x = 0x9E3779B97F4A7C15ull;
    for (int k = 0; k < 100000; k++) {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        double v;
        uint64_t bits = x;
        memcpy(&v, &bits, sizeof v);
        if (!isfinite(v)) continue;
        int n = rf_num_format(v, out, 32);
        assert_true(n > 0 && n <= 32);
        assert_non_null(strchr(out, '.')); /* a NASTRAN real has its point */
        int64_t i;
        double r;
        assert_int_equal(parse(out, &i, &r), RF_NUM_REAL);
        if (memcmp(&r, &v, sizeof v) != 0) fail_msg("%.17g written as %s read as %.17g", v, out, r);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_real_forms),
        cmocka_unit_test(test_integers_and_others),
        cmocka_unit_test(test_rounding_random),
        cmocka_unit_test(test_format_round_trip),
    };
    return cmocka_run_group_tests_name("num", tests, NULL, NULL);
}
