/* NASTRAN numbers: reading every real form NASTRAN accepts, writing the
 * shortest form that reads back exactly.
 *
 * A real needs a decimal point; its exponent may be written with E or D, or
 * with a bare sign after the mantissa: 1.-3 = 1.0E-3, 2.0261+7 = 2.0261E+7.
 * strtod() reads none of the bare-sign forms, so the mantissa and exponent are
 * scanned here, then converted either exactly (Clinger's fast path: a mantissa
 * of at most 15 digits times an exact power of ten up to 1e22 is one correctly
 * rounded IEEE operation) or, for longer inputs, by strtod() on a normalised
 * copy, which glibc also rounds correctly.
 */
#include "rflex/deck.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int is_digit(char c)
{
    return c >= '0' && c <= '9';
}

static int is_alpha(char c)
{
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
}

static const double pow10_exact[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                       1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

rf_numform rf_num_parse(const char *s, size_t n, int64_t *iv, double *rv)
{
    if (n == 0) return RF_NUM_BLANK;
    if (is_alpha(s[0])) return RF_NUM_STR;

    size_t k = 0;
    int neg = 0;
    if (s[k] == '+' || s[k] == '-') neg = s[k++] == '-';

    /* mantissa: digits [. digits]; significant digits kept in m (up to 19) */
    uint64_t m = 0;
    int nsig = 0, ndig = 0, dropped = 0, scale = 0, point = 0;
    for (; k < n; k++) {
        char c = s[k];
        if (is_digit(c)) {
            ndig++;
            if (nsig == 0 && c == '0') {
                if (point) scale--;
                continue; /* leading zero */
            }
            if (nsig < 19) {
                m = 10 * m + (uint64_t)(c - '0');
                nsig++;
                if (point) scale--;
            } else {
                dropped = dropped || c != '0';
                if (!point) scale++;
            }
        } else if (c == '.' && !point) {
            point = 1;
        } else {
            break;
        }
    }
    if (ndig == 0) return RF_NUM_BAD;

    /* exponent: E|D [sign] digits, or sign digits */
    int has_exp = 0, eneg = 0;
    long e = 0;
    if (k < n) {
        char c = s[k];
        if (c == 'E' || c == 'e' || c == 'D' || c == 'd') {
            k++;
            has_exp = 1;
        }
        if (k < n && (s[k] == '+' || s[k] == '-')) {
            eneg = s[k++] == '-';
            has_exp = 1;
        }
        if (!has_exp) return RF_NUM_BAD;
        size_t e0 = k;
        for (; k < n && is_digit(s[k]); k++)
            if (e < 100000) e = 10 * e + (s[k] - '0');
        if (k == e0) return RF_NUM_BAD;
    }
    if (k != n) return RF_NUM_BAD;

    if (!point && !has_exp) {
        /* integer: its own digits, range-checked to NASTRAN's 32 bits */
        int64_t v = 0;
        for (size_t j = (s[0] == '+' || s[0] == '-'); j < n; j++) {
            v = 10 * v + (s[j] - '0');
            if (v > 2147483648LL) return RF_NUM_BAD;
        }
        if (neg) v = -v;
        if (v > 2147483647LL || v < -2147483648LL) return RF_NUM_BAD;
        *iv = v;
        return RF_NUM_INT;
    }

    long ex = (eneg ? -e : e) + scale;
    double x;
    if (m == 0) {
        x = 0.0;
    } else if (nsig <= 15 && !dropped && ex >= -22 && ex <= 22) {
        x = ex >= 0 ? (double)m * pow10_exact[ex] : (double)m / pow10_exact[-ex];
    } else {
        /* the original text, normalised for strtod: D -> e, bare-sign exponent
           gets its e (1.-3 -> 1.e-3); strtod rounds correctly */
        char big[400];
        size_t bl = 0;
        if (n > sizeof big - 8) return RF_NUM_BAD;
        for (size_t j = (s[0] == '+' || s[0] == '-'); j < n; j++) {
            char c = s[j];
            if (c == 'D' || c == 'd') c = 'e';
            if ((c == '+' || c == '-') && (is_digit(s[j - 1]) || s[j - 1] == '.')) big[bl++] = 'e';
            big[bl++] = c;
        }
        big[bl] = 0;
        x = strtod(big, NULL);
        if (!isfinite(x)) return RF_NUM_BAD;
    }
    *rv = neg ? -x : x;
    return point ? RF_NUM_REAL : RF_NUM_NOPOINT;
}

/* Digits of x to p significant figures: sign, digit string and decimal exponent
 * such that |x| = d1.d2d3... * 10^e10. */
static void digits_of(double x, int p, char *dig, int *nd, int *e10)
{
    char buf[64];
    snprintf(buf, sizeof buf, "%.*e", p - 1, fabs(x));
    int j = 0;
    for (const char *q = buf; *q && *q != 'e'; q++)
        if (is_digit(*q)) dig[j++] = *q;
    while (j > 1 && dig[j - 1] == '0')
        j--; /* trailing zeros carry no information */
    dig[j] = 0;
    *nd = j;
    *e10 = (int)strtol(strchr(buf, 'e') + 1, NULL, 10);
}

int rf_num_format(double x, char *out, int width)
{
    if (!isfinite(x)) return 0;
    char dig[32];
    int nd = 0, e10 = 0;
    if (x == 0.0) {
        dig[0] = '0';
        dig[1] = 0;
        nd = 1;
    } else {
        for (int p = 1; p <= 17; p++) {
            digits_of(x, p, dig, &nd, &e10);
            char buf[64];
            snprintf(buf, sizeof buf, "%.*e", p - 1, fabs(x));
            if (strtod(buf, NULL) == fabs(x)) break;
        }
    }
    const char *sign = signbit(x) ? "-" : "";

    /* fixed form: 28000., 0.00125, 1.5 */
    char fixed[64] = "";
    if (x == 0.0) {
        snprintf(fixed, sizeof fixed, "%s0.", sign);
    } else if (e10 >= 0 && e10 < 20) {
        char *f = fixed + snprintf(fixed, sizeof fixed, "%s", sign);
        for (int i = 0; i <= e10 || i < nd; i++) {
            if (i == e10 + 1) *f++ = '.';
            *f++ = (char)(i < nd ? dig[i] : '0');
        }
        if (e10 + 1 >= nd) *f++ = '.';
        *f = 0;
    } else if (e10 < 0 && e10 > -20) {
        char *f = fixed + snprintf(fixed, sizeof fixed, "%s0.", sign);
        for (int i = 0; i < -e10 - 1; i++)
            *f++ = '0';
        memcpy(f, dig, (size_t)nd + 1);
    }
    /* exponent form: 1.5E-7 */
    char expo[64];
    snprintf(expo, sizeof expo, "%s%c.%sE%+d", sign, dig[0], dig + 1, e10);

    int lf = fixed[0] ? (int)strlen(fixed) : 1000, le = (int)strlen(expo);
    const char *best = (lf <= le + 2) ? fixed : expo;
    int lb = (int)strlen(best);
    if (lb > width) {
        best = lf < le ? fixed : expo;
        lb = (int)strlen(best);
        if (lb > width) return 0;
    }
    memcpy(out, best, (size_t)lb + 1);
    return lb;
}
