/* Private to src/model: the state of one model build. */
#ifndef RFLEX_MODEL_IMPL_H
#define RFLEX_MODEL_IMPL_H

#include <math.h>

#include "rflex/model.h"

typedef struct rf_csys {
    int32_t id;
    uint32_t card;
    int kind;     /* 0 basic, 1 CORD1R, 2 CORD2R */
    int32_t ref;  /* CORD2R: RID */
    int32_t g[3]; /* CORD1R: grids */
    int resolved;
    int bad;
    double o[3]; /* origin, basic */
    double T[9]; /* axes in basic, row-major: column j = axis j */
} rf_csys;

typedef struct rf_build {
    const rf_deck *deck;
    rf_diags *diags;
    rf_model *m;
    rf_csys *cs;
    size_t ncs;
    uint8_t *grid_done;
    int nerr;
} rf_build;

void rf_build_err(rf_build *b, uint32_t card, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
long rf_build_grid(const rf_build *b, int32_t id);
int rf_build_coords(rf_build *b);
const rf_csys *rf_csys_find(const rf_build *b, int32_t id);
void rf_csys_to_basic(const rf_csys *cs, const double xl[3], double xb[3]);
int rf_build_elements(rf_build *b);

static inline double rf_vnorm(double v[3])
{
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (n > 0)
        for (int i = 0; i < 3; i++)
            v[i] /= n;
    return n;
}
static inline void rf_vcross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}
/* y = T x (T row-major 3x3) */
static inline void rf_mat3_apply(const double T[9], const double x[3], double y[3])
{
    for (int i = 0; i < 3; i++)
        y[i] = T[3 * i] * x[0] + T[3 * i + 1] * x[1] + T[3 * i + 2] * x[2];
}

#endif
