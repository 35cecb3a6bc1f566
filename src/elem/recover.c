/* Element results at a state (see include/rflex/elem.h): the forces and
 * stresses of the model's beams and rods that the output tables print, from
 * the displacements by the linear elements or from the forces the solution
 * kept, and a tapered CBEAM's values at each of its stations, ends included. */
#include <string.h>

#include "rflex/elem.h"

void rf_beam_recover_forces(const rf_model *m, size_t j, const double *u, const double *ef,
                            double f[RF_BEAM_NF])
{
    if (ef)
        memcpy(f, ef + RF_BEAM_NF * j, RF_BEAM_NF * sizeof *f);
    else
        rf_beam_forces(m, &m->beams[j], u, f);
}

void rf_beam_recover_stresses(const rf_model *m, size_t j, const double *u, const double *ef,
                              double s[RF_BEAM_NS])
{
    double f[RF_BEAM_NF];
    rf_beam_recover_forces(m, j, u, ef, f);
    rf_beam_stresses_of(m, &m->beams[j], f, s);
}

void rf_rod_recover_forces(const rf_model *m, size_t j, const double *u, const double *ef,
                           double v[2])
{
    if (ef)
        v[0] = ef[RF_BEAM_NF * m->nbeams + 2 * j], v[1] = ef[RF_BEAM_NF * m->nbeams + 2 * j + 1];
    else
        rf_rod_forces(m, &m->rods[j], u, v);
}

void rf_rod_recover_stresses(const rf_model *m, size_t j, const double *u, const double *ef,
                             double v[2])
{
    const rf_rod *e = &m->rods[j];
    rf_rod_recover_forces(m, j, u, ef, v);
    v[0] = e->A > 0 ? v[0] / e->A : 0.0;        /* axial F / A */
    v[1] = e->J > 0 ? e->C * v[1] / e->J : 0.0; /* torsional C T / J */
}

int rf_beam_station_recover_forces(const rf_model *m, const rf_beam *e, int st,
                                   const double f[RF_BEAM_NF], double v[RF_BEAM_NSTF])
{
    int n = rf_beam_nstations(e);
    if (st > 0 && st <= n) {
        rf_beam_station_forces(m, e, st, f, v);
        return 1;
    }
    int b = st > 0; /* end B */
    v[0] = b;
    v[1] = f[2 * b], v[2] = f[2 * b + 1];
    for (int q = 4; q < RF_BEAM_NF; q++)
        v[q - 1] = f[q];
    return 1;
}

int rf_beam_station_recover_stresses(const rf_model *m, const rf_beam *e, int st,
                                     const double f[RF_BEAM_NF], double v[RF_BEAM_NSTS])
{
    int n = rf_beam_nstations(e);
    if (st > 0 && st <= n) return rf_beam_station_stresses(m, e, st, f, v);
    int b = st > 0; /* end B */
    v[0] = b;
    double s[RF_BEAM_NS];
    rf_beam_stresses_of(m, e, f, s);
    for (int q = 0; q < 4; q++)
        v[1 + q] = s[4 * b + q];
    v[5] = s[9 + 2 * b], v[6] = s[10 + 2 * b];
    return 1;
}
