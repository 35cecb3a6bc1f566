/* Corotational two-node beam (see include/rflex/elem.h): Crisfield's element
 * frame, carried through rigid motions of any size, with the linear beam of
 * the element library acting on the deformations relative to it (Battini and
 * Pacoste 2002 give the same variations). Notation:
 *   ends e_i = x_i + R_i w_i, l = |e_b - e_a|, r1 = (e_b - e_a) / l;
 *   q_i = R_i y0 (the reference y axis carried by each end), q = (q_a + q_b)/2,
 *   r3 = unit(r1 x q), r2 = r3 x r1, Rr = [r1 r2 r3];
 *   local deformations u = l - l0, theta_i = log(Rr^T R_i R0);
 *   local forces f7 = K7 (u, theta_a, theta_b), moments conjugate to the
 *   spins m_i = T^-T(theta_i) f7_i.
 * The variations are taken in the local frame on (d e_a, dw_a, d e_b, dw_b),
 * dw the spatial spin: the frame spins by dwr = G^T dp, the ends relative to
 * it by (I_i - G^T) dp, the chord stretches by r dp = e1 . (de_b - de_a). */
#include <math.h>
#include <string.h>

#include "../util/mat3.h"
#include "rflex/elem.h"

int rf_corot_beam(const rf_model *m, const rf_beam *e, rf_corot *c)
{
    double R[9], Kl[144];
    double L = rf_beam_local(m, e, R, Kl);
    if (!(L > 0)) return -1;
    static const int k7[7] = {6, 3, 4, 5, 9, 10, 11};
    memset(c, 0, sizeof *c);
    c->ga = e->ga, c->gb = e->gb;
    c->l0 = L;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            c->R0[3 * i + j] = R[3 * j + i]; /* columns: the element axes */
    memcpy(c->wa, e->wa, sizeof c->wa);
    memcpy(c->wb, e->wb, sizeof c->wb);
    for (int i = 0; i < 7; i++)
        for (int j = 0; j < 7; j++)
            c->K7[7 * i + j] = Kl[12 * k7[i] + k7[j]];
    memcpy(c->K12, Kl, sizeof c->K12);
    return 0;
}

int rf_corot_rod(const rf_model *m, const rf_rod *e, rf_corot *c)
{
    const rf_grid *A = &m->grids[e->ga], *B = &m->grids[e->gb];
    double x[3], v[3] = {0, 0, 0}, y[3], z[3];
    for (int i = 0; i < 3; i++)
        x[i] = B->x[i] - A->x[i];
    double L = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    if (!(L > 0)) return -1;
    for (int i = 0; i < 3; i++)
        x[i] /= L;
    v[fabs(x[0]) <= fabs(x[1]) && fabs(x[0]) <= fabs(x[2]) ? 0
      : fabs(x[1]) <= fabs(x[2])                           ? 1
                                                           : 2] = 1;
    rf_cross(x, v, z);
    double nz = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (int i = 0; i < 3; i++)
        z[i] /= nz;
    rf_cross(z, x, y);
    memset(c, 0, sizeof *c);
    c->ga = e->ga, c->gb = e->gb;
    c->l0 = L;
    for (int i = 0; i < 3; i++)
        c->R0[3 * i] = x[i], c->R0[3 * i + 1] = y[i], c->R0[3 * i + 2] = z[i];
    c->K7[0] = e->E * e->A / L;
    double kt = e->G * e->J / L; /* torsion: theta_a1 against theta_b1 */
    c->K7[7 * 1 + 1] = c->K7[7 * 4 + 4] = kt;
    c->K7[7 * 1 + 4] = c->K7[7 * 4 + 1] = -kt;
    double ka = c->K7[0]; /* the 12x12: axial 0-6, torsion 3-9 */
    c->K12[0] = c->K12[12 * 6 + 6] = ka, c->K12[6] = c->K12[12 * 6] = -ka;
    c->K12[13 * 3] = c->K12[13 * 9] = kt, c->K12[12 * 3 + 9] = c->K12[12 * 9 + 3] = -kt;
    return 0;
}

void rf_corot_damp(const rf_corot *c, const rf_corot_local *loc, const double v[12], double coef,
                   double fd[12], double *Cd)
{
    const double *Rr = loc->Rr, *r[2] = {loc->ra, loc->rb};
    double vl[12], fl[12];
    for (int s = 0; s < 2; s++) { /* end velocities, then into the frame */
        double ve[3], wr[3];
        rf_cross(v + 6 * s + 3, r[s], wr);
        for (int i = 0; i < 3; i++)
            ve[i] = v[6 * s + i] + wr[i];
        rf_m3tv(Rr, ve, vl + 6 * s);
        rf_m3tv(Rr, v + 6 * s + 3, vl + 6 * s + 3);
    }
    /* K12 vl = B^T K7 B vl: K12 is the linear element, whose six rigid motions
       it annihilates, and B takes the local velocities to the seven deformation
       rates (stretch; each end's spin less the chord's, (0, -(w_b - w_a),
       v_b - v_a) / l0; a common twist K7 annihilates itself) */
    double il = 1.0 / c->l0, wcy = -(vl[8] - vl[2]) * il, wcz = (vl[7] - vl[1]) * il;
    const double d7[7] = {vl[6] - vl[0], vl[3],        vl[4] - wcy, vl[5] - wcz,
                          vl[9],         vl[10] - wcy, vl[11] - wcz};
    double g[7];
    for (int i = 0; i < 7; i++) {
        const double *k = c->K7 + 7 * i;
        g[i] = coef * ((k[0] * d7[0] + k[1] * d7[1] + k[2] * d7[2] + k[3] * d7[3]) +
                       (k[4] * d7[4] + k[5] * d7[5] + k[6] * d7[6]));
    }
    double gy = (g[2] + g[5]) * il, gz = (g[3] + g[6]) * il;
    fl[0] = -g[0], fl[1] = gz, fl[2] = -gy, fl[3] = g[1], fl[4] = g[2], fl[5] = g[3];
    fl[6] = g[0], fl[7] = -gz, fl[8] = gy, fl[9] = g[4], fl[10] = g[5], fl[11] = g[6];
    for (int s = 0; s < 2; s++) {
        double fe[3], me[3], rf[3];
        rf_m3v(Rr, fl + 6 * s, fe);
        rf_m3v(Rr, fl + 6 * s + 3, me);
        rf_cross(r[s], fe, rf);
        for (int i = 0; i < 3; i++)
            fd[6 * s + i] = fe[i], fd[6 * s + 3 + i] = me[i] + rf[i];
    }
    if (!Cd) return;
    /* Cd = T^T (E K12 E^T) T c, T = [I -S(r); 0 I] per end */
    double G[144], Tm[144] = {0}, X[144];
    for (int bi = 0; bi < 4; bi++)
        for (int bj = 0; bj < 4; bj++) {
            double blk[9], t1[9];
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++)
                    blk[3 * i + j] = coef * c->K12[12 * (3 * bi + i) + 3 * bj + j];
            rf_m3m(Rr, blk, t1);
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++)
                    G[12 * (3 * bi + i) + 3 * bj + j] = t1[3 * i] * Rr[3 * j] +
                                                        t1[3 * i + 1] * Rr[3 * j + 1] +
                                                        t1[3 * i + 2] * Rr[3 * j + 2];
        }
    for (int s = 0; s < 2; s++) {
        double S[9];
        rf_skew(r[s], S);
        for (int i = 0; i < 6; i++)
            Tm[12 * (6 * s + i) + 6 * s + i] = 1;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                Tm[12 * (6 * s + i) + 6 * s + 3 + j] = -S[3 * i + j];
    }
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++) {
            double sum = 0;
            for (int k = 0; k < 12; k++)
                sum += G[12 * i + k] * Tm[12 * k + j];
            X[12 * i + j] = sum;
        }
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++) {
            double sum = 0;
            for (int k = 0; k < 12; k++)
                sum += Tm[12 * k + i] * X[12 * k + j];
            Cd[12 * i + j] = sum;
        }
}

int rf_corot_eval(const rf_corot *c, const double xa[3], const double Ra[9], const double xb[3],
                  const double Rb[9], double f[12], double *K, rf_corot_local *loc)
{
    double ra[3] = {0, 0, 0}, rb[3] = {0, 0, 0}, d[3];
    int has_off = c->wa[0] != 0 || c->wa[1] != 0 || c->wa[2] != 0 || c->wb[0] != 0 ||
                  c->wb[1] != 0 || c->wb[2] != 0;
    if (has_off) {
        rf_m3v(Ra, c->wa, ra);
        rf_m3v(Rb, c->wb, rb);
    }
    for (int i = 0; i < 3; i++)
        d[i] = (xb[i] + rb[i]) - (xa[i] + ra[i]);
    double ln = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(ln > 1e-9 * c->l0)) return -1;
    double il = 1.0 / ln, r1[3] = {d[0] * il, d[1] * il, d[2] * il};
    /* P_i = R_i R0, the reference element axes carried by each end: its second
       column is q_i = R_i y0 */
    double Pa[9], Pb[9], qa[3], qb[3], q[3], r2[3], r3[3];
    rf_m3m(Ra, c->R0, Pa);
    rf_m3m(Rb, c->R0, Pb);
    for (int i = 0; i < 3; i++)
        qa[i] = Pa[3 * i + 1], qb[i] = Pb[3 * i + 1];
    for (int i = 0; i < 3; i++)
        q[i] = 0.5 * (qa[i] + qb[i]);
    rf_cross(r1, q, r3);
    double n3 = sqrt(r3[0] * r3[0] + r3[1] * r3[1] + r3[2] * r3[2]);
    if (!(n3 > 1e-9)) return -1; /* the ends' y axes turned onto the chord */
    for (int i = 0; i < 3; i++)
        r3[i] /= n3;
    rf_cross(r3, r1, r2);
    double Rr[9];
    for (int i = 0; i < 3; i++)
        Rr[3 * i] = r1[i], Rr[3 * i + 1] = r2[i], Rr[3 * i + 2] = r3[i];

    /* local deformations and forces: theta_i = log(X_i), X_i = Rr^T P_i, whose
       second column is q_i in the frame */
    double Ta[9], Tb[9], th[2][3], Xa[9], Xb[9];
    rf_m3tm(Rr, Pa, Xa);
    rf_m3tm(Rr, Pb, Xb);
    rf_rot_log(Xa, th[0]);
    rf_rot_log(Xb, th[1]);
    double dl[7] = {ln - c->l0, th[0][0], th[0][1], th[0][2], th[1][0], th[1][1], th[1][2]};
    double fl[7];
    for (int i = 0; i < 7; i++) {
        const double *k = c->K7 + 7 * i;
        fl[i] = (k[0] * dl[0] + k[1] * dl[1] + k[2] * dl[2] + k[3] * dl[3]) +
                (k[4] * dl[4] + k[5] * dl[5] + k[6] * dl[6]);
    }
    if (loc) {
        memcpy(loc->f7, fl, sizeof fl);
        memcpy(loc->d7, dl, sizeof dl);
        memcpy(loc->Rr, Rr, sizeof Rr);
        memcpy(loc->ra, ra, sizeof ra);
        memcpy(loc->rb, rb, sizeof rb);
    }
    double N = fl[0], mb[6]; /* moments conjugate to the spins: T^-T m */
    rf_rot_tinvt_mul(th[0], fl + 1, mb);
    rf_rot_tinvt_mul(th[1], fl + 4, mb + 3);

    /* the frame's spin G^T (3x12, local): G^T dp = dwr, with
       eta = q1 / q2, e_ij = q_i,j / q2 (q, q_a, q_b in the frame) */
    double qla[3] = {Xa[1], Xa[4], Xa[7]}, qlb[3] = {Xb[1], Xb[4], Xb[7]};
    double q2 = 0.5 * (qla[1] + qlb[1]), eta = 0.5 * (qla[0] + qlb[0]) / q2;
    double e11 = qla[0] / q2, e12 = qla[1] / q2, e21 = qlb[0] / q2, e22 = qlb[1] / q2;
    /* f_loc = B^T (N, m_a, m_b), B = [r; P], P = [I_a; I_b] - [G^T; G^T]: the
       stretch's -N e1 and N e1 at the ends, each end's moment, less
       G (m_a + m_b); G^T's nonzero entries written out */
    const double ms[3] = {mb[0] + mb[3], mb[1] + mb[4], mb[2] + mb[5]};
    double floc[12];
    double g2 = (eta * ms[0] + ms[1]) * il;
    floc[0] = -N, floc[1] = ms[2] * il, floc[2] = -g2;
    floc[3] = mb[0] - 0.5 * e12 * ms[0], floc[4] = mb[1] + 0.5 * e11 * ms[0], floc[5] = mb[2];
    floc[6] = N, floc[7] = -ms[2] * il, floc[8] = g2;
    floc[9] = mb[3] - 0.5 * e22 * ms[0], floc[10] = mb[4] + 0.5 * e21 * ms[0], floc[11] = mb[5];
    /* to basic, then from the offset ends to the grids */
    double fe[12];
    for (int k = 0; k < 4; k++)
        rf_m3v(Rr, floc + 3 * k, fe + 3 * k);
    memcpy(f, fe, sizeof fe);
    if (has_off) {
        double mo[3];
        rf_cross(ra, fe, mo);
        for (int i = 0; i < 3; i++)
            f[3 + i] += mo[i];
        rf_cross(rb, fe + 6, mo);
        for (int i = 0; i < 3; i++)
            f[9 + i] += mo[i];
    }
    if (!K) return 0;
    double GT[3][12];
    memset(GT, 0, sizeof GT);
    GT[0][2] = eta * il, GT[0][3] = e12 / 2, GT[0][4] = -e11 / 2;
    GT[0][8] = -eta * il, GT[0][9] = e22 / 2, GT[0][10] = -e21 / 2;
    GT[1][2] = il, GT[1][8] = -il;
    GT[2][1] = -il, GT[2][7] = il;
    rf_rot_tinv(th[0], Ta);
    rf_rot_tinv(th[1], Tb);

    double B[7][12]; /* d(u, theta_a, theta_b)-spins / dp, local */
    memset(B, 0, sizeof B);
    B[0][0] = -1, B[0][6] = 1;
    for (int s = 0; s < 2; s++)
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 12; j++)
                B[1 + 3 * s + i][j] = -GT[i][j];
            B[1 + 3 * s + i][3 + 6 * s + i] += 1;
        }

    /* Ka = Ba^T K7 Ba + diag(0, H_a T_a, H_b T_b), Ba = diag(1, T_a, T_b) */
    double Ba[49] = {0}, Ka[49], Ha[9], Hb[9], HT[9];
    Ba[0] = 1;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            Ba[7 * (1 + i) + 1 + j] = Ta[3 * i + j];
            Ba[7 * (4 + i) + 4 + j] = Tb[3 * i + j];
        }
    double KB[49];
    for (int i = 0; i < 7; i++)
        for (int j = 0; j < 7; j++) {
            double s = 0;
            for (int k = 0; k < 7; k++)
                s += c->K7[7 * i + k] * Ba[7 * k + j];
            KB[7 * i + j] = s;
        }
    for (int i = 0; i < 7; i++)
        for (int j = 0; j < 7; j++) {
            double s = 0;
            for (int k = 0; k < 7; k++)
                s += Ba[7 * k + i] * KB[7 * k + j];
            Ka[7 * i + j] = s;
        }
    rf_rot_tinv_dm(th[0], fl + 1, Ha);
    rf_rot_tinv_dm(th[1], fl + 4, Hb);
    rf_m3m(Ha, Ta, HT);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            Ka[7 * (1 + i) + 1 + j] += HT[3 * i + j];
    rf_m3m(Hb, Tb, HT);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            Ka[7 * (4 + i) + 4 + j] += HT[3 * i + j];

    double Kl[144], KaB[7][12];
    for (int i = 0; i < 7; i++)
        for (int j = 0; j < 12; j++) {
            double s = 0;
            for (int k = 0; k < 7; k++)
                s += Ka[7 * i + k] * B[k][j];
            KaB[i][j] = s;
        }
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++) {
            double s = 0;
            for (int k = 0; k < 7; k++)
                s += B[k][i] * KaB[k][j];
            Kl[12 * i + j] = s;
        }
    /* the frame turning the local forces: -S(f_loc,k) G^T for each block k */
    for (int k = 0; k < 4; k++) {
        double S[9];
        rf_skew(floc + 3 * k, S);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 12; j++)
                Kl[12 * (3 * k + i) + j] -=
                    S[3 * i] * GT[0][j] + S[3 * i + 1] * GT[1][j] + S[3 * i + 2] * GT[2][j];
    }
    /* -d(G msum) at fixed msum = m_a + m_b: through 1/l and through eta */
    double gt[12] = {0};
    for (int j = 0; j < 12; j++) {
        if (j % 6 >= 3) continue; /* translation entries carry 1/l */
        gt[j] = GT[0][j] * ms[0] + GT[1][j] * ms[1] + GT[2][j] * ms[2];
    }
    gt[2] -= GT[0][2] * ms[0], gt[8] -= GT[0][8] * ms[0]; /* the eta part varies below */
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++)
            Kl[12 * i + j] += gt[i] * (j == 6 ? 1.0 : j == 0 ? -1.0 : 0.0) / ln;
    /* eta = q1 / q2 and eta_ij = q_i,j / q2, dq_i = S(q_i) (G^T - I_i) dp */
    double dqa[3][12], dqb[3][12], Sa[9], Sb[9];
    rf_skew(qla, Sa);
    rf_skew(qlb, Sb);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 12; j++) {
            double sa = 0, sb = 0;
            for (int k = 0; k < 3; k++) {
                double g = GT[k][j];
                sa += Sa[3 * i + k] * (g - (j == 3 + k ? 1.0 : 0.0));
                sb += Sb[3 * i + k] * (g - (j == 9 + k ? 1.0 : 0.0));
            }
            dqa[i][j] = sa, dqb[i][j] = sb;
        }
    double m1 = ms[0];
    for (int j = 0; j < 12; j++) {
        double dq1 = 0.5 * (dqa[0][j] + dqb[0][j]), dq2 = 0.5 * (dqa[1][j] + dqb[1][j]);
        double deta = (dq1 - eta * dq2) / q2 / ln * m1;
        double d11 = (dqa[0][j] - e11 * dq2) / q2, d12 = (dqa[1][j] - e12 * dq2) / q2;
        double d21 = (dqb[0][j] - e21 * dq2) / q2, d22 = (dqb[1][j] - e22 * dq2) / q2;
        /* the l part of eta m1 / l */
        double dl_j = (j == 6 ? 1.0 : j == 0 ? -1.0 : 0.0) / ln;
        double detal = deta - eta * m1 / ln * dl_j;
        Kl[12 * 2 + j] -= detal;
        Kl[12 * 8 + j] += detal;
        Kl[12 * 3 + j] -= 0.5 * m1 * d12;
        Kl[12 * 4 + j] += 0.5 * m1 * d11;
        Kl[12 * 9 + j] -= 0.5 * m1 * d22;
        Kl[12 * 10 + j] += 0.5 * m1 * d21;
    }
    /* to basic: K = E Kl E^T */
    double Ke[144];
    for (int bi = 0; bi < 4; bi++)
        for (int bj = 0; bj < 4; bj++) {
            double blk[9], t1[9], t2[9];
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++)
                    blk[3 * i + j] = Kl[12 * (3 * bi + i) + 3 * bj + j];
            rf_m3m(Rr, blk, t1);
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++)
                    t2[3 * i + j] = t1[3 * i] * Rr[3 * j] + t1[3 * i + 1] * Rr[3 * j + 1] +
                                    t1[3 * i + 2] * Rr[3 * j + 2];
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++)
                    Ke[12 * (3 * bi + i) + 3 * bj + j] = t2[3 * i + j];
        }
    /* offsets: de = dx - S(r) dw at each end, K = Tm^T Ke Tm + the turn of r */
    if (!has_off) {
        memcpy(K, Ke, sizeof Ke);
        return 0;
    }
    double Tm[144] = {0};
    for (int s = 0; s < 2; s++) {
        double S[9];
        rf_skew(s ? rb : ra, S);
        for (int i = 0; i < 6; i++)
            Tm[12 * (6 * s + i) + 6 * s + i] = 1;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                Tm[12 * (6 * s + i) + 6 * s + 3 + j] = -S[3 * i + j];
    }
    double KT[144];
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++) {
            double s = 0;
            for (int k = 0; k < 12; k++)
                s += Ke[12 * i + k] * Tm[12 * k + j];
            KT[12 * i + j] = s;
        }
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++) {
            double s = 0;
            for (int k = 0; k < 12; k++)
                s += Tm[12 * k + i] * KT[12 * k + j];
            K[12 * i + j] = s;
        }
    for (int s = 0; s < 2; s++) {
        const double *r = s ? rb : ra, *fv = fe + 6 * s;
        double fr = r[0] * fv[0] + r[1] * fv[1] + r[2] * fv[2];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                K[12 * (6 * s + 3 + i) + 6 * s + 3 + j] += r[i] * fv[j] - (i == j) * fr;
    }
    return 0;
}
