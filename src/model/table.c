/* TABLED1-4 evaluation (see include/rflex/model.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model_impl.h"

int rf_table_build(const rf_card *c, rf_table *t)
{
    memset(t, 0, sizeof *t);
    t->id = (int32_t)rf_card_int(c, 0);
    t->kind = c->type == RF_C_TABLED1   ? 1
              : c->type == RF_C_TABLED2 ? 2
              : c->type == RF_C_TABLED3 ? 3
                                        : 4;
    if (t->kind == 1) {
        char s[9];
        t->xlog = !strcmp(rf_card_str(c, 1, s), "LOG");
        t->ylog = !strcmp(rf_card_str(c, 2, s), "LOG");
    } else {
        t->x1 = rf_card_real(c, 1);
        t->x2 = t->kind >= 3 ? rf_card_real(c, 2) : 1.0;
        if (t->kind == 4) t->x3 = rf_card_real(c, 3), t->x4 = rf_card_real(c, 4);
    }
    size_t cap = c->n > 8 ? c->n - 8 : 1;
    t->x = malloc(cap * sizeof *t->x);
    t->y = malloc(cap * sizeof *t->y);
    if (!t->x || !t->y) {
        rf_table_free(t);
        return -1;
    }
    for (uint32_t q = 8; q < c->n; q += t->kind == 4 ? 1 : 2) {
        if (rf_card_kind(c, q) == RF_STR) {
            char w[9];
            if (!strcmp(rf_card_str(c, q, w), "ENDT")) break;
        }
        if (t->kind == 4) {
            t->y[t->n++] = rf_card_real(c, q);
            continue;
        }
        if (q + 1 >= c->n) break;
        if (rf_card_kind(c, q) != RF_REAL || rf_card_kind(c, q + 1) != RF_REAL) continue; /* SKIP */
        t->x[t->n] = rf_card_real(c, q);
        t->y[t->n++] = rf_card_real(c, q + 1);
    }
    /* NOLINTNEXTLINE(clang-analyzer-core.UndefinedBinaryOperatorResult): x[0..n) are set above */
    if (t->kind != 4 && t->n >= 2 && t->x[t->n - 1] < t->x[0])
        for (size_t a = 0, b = t->n - 1; a < b; a++, b--) {
            double tx = t->x[a], ty = t->y[a];
            t->x[a] = t->x[b], t->y[a] = t->y[b];
            t->x[b] = tx, t->y[b] = ty;
        }
    return 0;
}

/* Between (xa, ya) and (xb, yb), xa < xb, on the table's axes; outside
 * [xa, xb] the same line extends. */
static double between(const rf_table *t, double xa, double ya, double xb, double yb, double x)
{
    double s = t->xlog ? log(x / xa) / log(xb / xa) : (x - xa) / (xb - xa);
    if (t->ylog) return exp((1 - s) * log(ya) + s * log(yb));
    return (1 - s) * ya + s * yb;
}

/* The interval of x among X[0..n-1] (n >= 2): the last point at or below x,
 * the first or the last interval outside the table */
static size_t interval(const double *X, size_t n, double x)
{
    if (x <= X[0]) return 0;
    if (x >= X[n - 1]) return n - 2;
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (X[mid] <= x)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

double rf_table_eval(const rf_table *t, double x)
{
    if (t->kind == 4) {
        double xh = x < t->x3 ? t->x3 : x > t->x4 ? t->x4 : x, r = (xh - t->x1) / t->x2, y = 0;
        for (size_t i = t->n; i-- > 0;)
            y = y * r + t->y[i];
        return y;
    }
    double xx = t->kind == 1 ? x : (x - t->x1) / (t->kind == 3 ? t->x2 : 1.0);
    const double *X = t->x, *Y = t->y;
    size_t n = t->n;
    if (n == 0) return 0.0;
    if (n == 1) return Y[0];
    size_t lo = interval(X, n, xx);
    if (X[lo] == xx && lo > 0 && X[lo - 1] == xx) return 0.5 * (Y[lo - 1] + Y[lo]); /* a jump */
    return between(t, X[lo], Y[lo], X[lo + 1], Y[lo + 1], xx);
}

int rf_table_lerp(const rf_table *t, double x, size_t *lo, double *s)
{
    if (t->kind != 1 || t->xlog || t->ylog || t->n < 2) return -1;
    size_t k = interval(t->x, t->n, x);
    if (t->x[k] == x && k > 0 && t->x[k - 1] == x) return -1; /* a jump */
    *lo = k, *s = (x - t->x[k]) / (t->x[k + 1] - t->x[k]);
    return 0;
}

void rf_table_free(rf_table *t)
{
    free(t->x);
    free(t->y);
    t->x = t->y = NULL;
    t->n = 0;
}
