/* The engine-independent adapter code (subsim/adapter.h): frame mapping and its round trips in
 * all six up-axis choices, physical meaning of the mapping, validation messages, the symmetric
 * eigen solver, the added-mass split (rigid transfer, alpha, residual, spectral radius against
 * an independent power iteration), and the engine wrench: a Newton-Euler engine of the inflated
 * body fed with it reproduces the reference equation's acceleration exactly.
 * Engine-free (label common); it lives in engine_ode/ until tests/CMakeLists.txt lists it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ss_test.h"
#include "subsim/adapter.h"

#define PI 3.14159265358979323846

static unsigned long rng_state = 12345;
static double urand(void) /* uniform in [-1, 1) */
{
    rng_state = rng_state * 6364136223846793005ul + 1442695040888963407ul;
    return (double)(rng_state >> 11) / 4503599627370496.0 - 1.0;
}

static void cross(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static void random_state(double x[13])
{
    for (int i = 0; i < 3; i++) x[i] = 20.0 * urand();
    double q[4] = {urand(), urand(), urand(), urand()}, n = 0;
    for (int i = 0; i < 4; i++) n += q[i] * q[i];
    n = sqrt(n);
    for (int i = 0; i < 4; i++) x[3 + i] = q[i] / n;
    for (int i = 0; i < 6; i++) x[7 + i] = 2.0 * urand();
}

/* rotation-aware distance of two quaternions: 1 - |q1.q2| */
static double quat_dist(const double *a, const double *b)
{
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    return 1.0 - fabs(d);
}

static void test_frames_roundtrip(void)
{
    double worst_x = 0, worst_e = 0;
    for (int axis = 0; axis < 3; axis++)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            ssWorldFrame f = {axis, sgn, 3.5};
            ssFrameMap m;
            ssError err = {0};
            SS_CHECK_EQ_INT("frame map init", SS_OK, ss_frame_map_init(&m, &f, -1.25, &err));
            /* C is a proper rotation */
            const double(*C)[3] = SS_CONST_M3(m.C);
            double det = C[0][0] * (C[1][1] * C[2][2] - C[1][2] * C[2][1]) - C[0][1] * (C[1][0] * C[2][2] - C[1][2] * C[2][0]) +
                         C[0][2] * (C[1][0] * C[2][1] - C[1][1] * C[2][0]);
            SS_CHECK_NEAR("det C = +1", 1.0, det, 1e-15);
            /* down = -up */
            SS_CHECK_NEAR("down row is -up", -(double)sgn, C[2][axis], 0.0);
            /* the sea surface lands on ned_sea_z */
            double pe[3] = {7.0, -3.0, 2.0}, pn[3];
            pe[axis] = sgn * f.sea_level;
            ss_frame_pos_to_ned(&m, pe, pn);
            SS_CHECK_NEAR("engine sea surface -> NED z = ned_sea_z", -1.25, pn[2], 1e-14);
            for (int trial = 0; trial < 50; trial++) {
                double x[13], y[13], p[3] = {urand(), 0.1 * urand(), 0.1 * urand()};
                random_state(x);
                ssEngineBody eb, eb2;
                ss_frame_state_to_engine(&m, x, p, &eb);
                ss_frame_state_from_engine(&m, &eb, p, y);
                for (int i = 0; i < 13; i++)
                    if (i < 3 || i >= 7) worst_x = fmax(worst_x, fabs(x[i] - y[i]));
                worst_x = fmax(worst_x, quat_dist(x + 3, y + 3));
                ss_frame_state_to_engine(&m, y, p, &eb2);
                for (int i = 0; i < 3; i++) {
                    worst_e = fmax(worst_e, fabs(eb.pos[i] - eb2.pos[i]));
                    worst_e = fmax(worst_e, fabs(eb.lin_vel[i] - eb2.lin_vel[i]));
                    worst_e = fmax(worst_e, fabs(eb.ang_vel[i] - eb2.ang_vel[i]));
                }
                worst_e = fmax(worst_e, quat_dist(eb.quat, eb2.quat));
                /* the reference point P really is at p: same world point both ways */
                double Rn[3][3], pw[3], pn2[3];
                ss_quat_to_matrix(x + 3, Rn);
                for (int i = 0; i < 3; i++) pw[i] = x[i] + Rn[i][0] * p[0] + Rn[i][1] * p[1] + Rn[i][2] * p[2];
                ss_frame_pos_to_ned(&m, eb.pos, pn2);
                for (int i = 0; i < 3; i++) worst_e = fmax(worst_e, fabs(pw[i] - pn2[i]));
            }
        }
    printf("frames: round trip over 6 up-axis choices x 50 states: state %.2g, engine %.2g\n", worst_x, worst_e);
    SS_CHECK_NEAR("state -> engine -> state", 0.0, worst_x, 1e-12);
    SS_CHECK_NEAR("engine -> state -> engine", 0.0, worst_e, 1e-12);
}

/* What the default z-up mapping means physically. */
static void test_frames_meaning(void)
{
    ssWorldFrame f = ss_default_world_frame();
    ssFrameMap m;
    SS_CHECK_EQ_INT("default frame", SS_OK, ss_frame_map_init(&m, &f, 0.0, NULL));
    double pe[3] = {1, 2, -10}, pn[3];
    ss_frame_pos_to_ned(&m, pe, pn);
    SS_CHECK_NEAR("north = engine x", 1.0, pn[0], 0);
    SS_CHECK_NEAR("east = -engine y", -2.0, pn[1], 0);
    SS_CHECK_NEAR("depth = -engine z", 10.0, pn[2], 0);
    ssEngineBody eb = {{0, 0, -10}, {1, 0, 0, 0}, {1, 0, 0.5}, {0, 0, 0.2}};
    const double O[3] = {0, 0, 0};
    double x[13];
    ss_frame_state_from_engine(&m, &eb, O, x);
    double rpy[3];
    ss_quat_to_euler(x + 3, rpy);
    SS_CHECK_NEAR("upright, heading north: roll", 0.0, rpy[0], 1e-15);
    SS_CHECK_NEAR("upright, heading north: pitch", 0.0, rpy[1], 1e-15);
    SS_CHECK_NEAR("upright, heading north: yaw", 0.0, rpy[2], 1e-15);
    SS_CHECK_NEAR("forward speed u", 1.0, x[7], 1e-15);
    SS_CHECK_NEAR("rising at 0.5 m/s: w = -0.5 (FRD)", -0.5, x[9], 1e-15);
    SS_CHECK_NEAR("turning to port (CCW from above): r < 0", -0.2, x[12], 1e-15);
    /* nose up by 10 deg: rotation about engine -y (x towards +z) = positive pitch */
    double a = 10.0 * PI / 180.0;
    ssEngineBody ep = {{0, 0, 0}, {cos(a / 2), 0, -sin(a / 2), 0}, {0, 0, 0}, {0, 0, 0}};
    ss_frame_state_from_engine(&m, &ep, O, x);
    ss_quat_to_euler(x + 3, rpy);
    SS_CHECK_NEAR("nose up 10 deg in engine = pitch +10 deg", a, rpy[1], 1e-14);
    /* y-up world: engine +y velocity is rising */
    ssWorldFrame fy = {1, 1, 0.0};
    ssFrameMap my;
    ss_frame_map_init(&my, &fy, 0.0, NULL);
    ssEngineBody ey = {{0, -5, 0}, {1, 0, 0, 0}, {0, 0.3, 0}, {0, 0, 0}};
    ss_frame_state_from_engine(&my, &ey, O, x);
    SS_CHECK_NEAR("y-up: depth = -engine y", 5.0, x[2], 0);
    SS_CHECK_NEAR("y-up: rising w = -0.3", -0.3, x[9], 1e-15);
    /* tensors: C^T I C keeps the eigenvalues and flips the xy, xz products for z-up */
    double I[3][3] = {{2, -0.1, 0.2}, {-0.1, 3, -0.3}, {0.2, -0.3, 4}}, Ie[3][3];
    ss_frame_tensor_from_frd(&m, SS_CONST_M3(I), Ie);
    SS_CHECK_NEAR("z-up tensor: Ixy flips", 0.1, Ie[0][1], 1e-15);
    SS_CHECK_NEAR("z-up tensor: Ixz flips", -0.2, Ie[0][2], 1e-15);
    SS_CHECK_NEAR("z-up tensor: Iyz stays", -0.3, Ie[1][2], 1e-15);
    /* bad frames */
    ssError err = {0};
    ssWorldFrame bad = {3, 1, 0};
    SS_CHECK_EQ_INT("up_axis 3 rejected", SS_ERR_INVALID, ss_frame_map_init(&m, &bad, 0, &err));
    SS_CHECK("names frame.up_axis", strcmp(err.field, "frame.up_axis") == 0);
    ssWorldFrame bad2 = {2, 0, 0};
    SS_CHECK_EQ_INT("up_sign 0 rejected", SS_ERR_INVALID, ss_frame_map_init(&m, &bad2, 0, &err));
    ssWorldFrame bad3 = {2, 1, NAN};
    SS_CHECK_EQ_INT("NaN sea level rejected", SS_ERR_INVALID, ss_frame_map_init(&m, &bad3, 0, &err));
    SS_CHECK("names frame.sea_level", strcmp(err.field, "frame.sea_level") == 0);
}

static void test_validation(void)
{
    ssMassProps mp = {100.0, {0.1, 0, 0.02}, {{10, 0.5, 0}, {0.5, 50, 0}, {0, 0, 50}}};
    ssError err = {0};
    SS_CHECK_EQ_INT("valid props", SS_OK, ss_massprops_check(&mp, "boat", &err));
    ssMassProps b = mp;
    b.mass = NAN;
    SS_CHECK_EQ_INT("NaN mass", SS_ERR_INVALID, ss_massprops_check(&b, "boat", &err));
    SS_CHECK("field boat.mass", strcmp(err.field, "boat.mass") == 0);
    SS_CHECK("message names the value", strstr(err.message, "nan") != NULL);
    b = mp;
    b.mass = 0.0;
    SS_CHECK_EQ_INT("zero mass", SS_ERR_INVALID, ss_massprops_check(&b, "boat", &err));
    b = mp;
    b.com[1] = INFINITY;
    SS_CHECK_EQ_INT("infinite COM", SS_ERR_INVALID, ss_massprops_check(&b, "engine", &err));
    SS_CHECK("field engine.com", strcmp(err.field, "engine.com") == 0);
    b = mp;
    b.inertia[0][1] = 0.7;
    SS_CHECK_EQ_INT("asymmetric tensor", SS_ERR_INVALID, ss_massprops_check(&b, "boat", &err));
    SS_CHECK("field boat.inertia", strcmp(err.field, "boat.inertia") == 0);
    b = mp;
    b.inertia[0][1] = b.inertia[1][0] = 30.0; /* 10*50 - 900 < 0 */
    SS_CHECK_EQ_INT("indefinite tensor", SS_ERR_INVALID, ss_massprops_check(&b, "boat", &err));
    SS_CHECK("message says positive definite", strstr(err.message, "positive definite") != NULL);
    printf("validation: e.g. \"%s\"\n", err.message);
}

static void test_eigen(void)
{
    /* Q diag(d) Q^T with a known rotation */
    const double d[3] = {-2.0, 0.5, 7.0};
    double Q[3][3], A[9];
    ss_quat_to_matrix((const double[4]){0.8, 0.2, -0.4, 0.4}, Q);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = 0;
            for (int k = 0; k < 3; k++) s += Q[i][k] * d[k] * Q[j][k];
            A[i * 3 + j] = s;
        }
    double e[3];
    ss_sym_eigenvalues(3, A, e);
    for (int i = 0; i < 3; i++) SS_CHECK_NEAR("3x3 eigenvalue", d[i], e[i], 1e-13);
    double B[36] = {0}, eb[6];
    for (int i = 0; i < 6; i++) {
        B[i * 6 + i] = 2.0;
        if (i < 5) B[i * 6 + i + 1] = B[(i + 1) * 6 + i] = -1.0;
    }
    ss_sym_eigenvalues(6, B, eb);
    for (int k = 0; k < 6; k++) /* tridiag(-1, 2, -1): 2 - 2 cos(k pi / 7) */
        SS_CHECK_NEAR("6x6 tridiagonal eigenvalue", 2.0 - 2.0 * cos((double)(k + 1) * PI / 7.0), eb[k], 1e-13);
}

/* A representative added-mass matrix about O: slender body with heave/sway added mass `ratio`
 * times m, pitch/yaw added inertia to match, and appendage couplings (sway-yaw, heave-pitch,
 * sway-roll) of a fixed size `coupling` x m (kg m), as fin strips give. */
static void sample_ma_c(double ma[6][6], double m, double ratio, double coupling)
{
    memset(ma, 0, sizeof(double) * 36);
    ma[0][0] = 0.03 * m;
    ma[1][1] = ratio * m;
    ma[2][2] = 0.9 * ratio * m;
    ma[3][3] = 0.5;
    ma[4][4] = 0.8 * ratio * m * 0.6;
    ma[5][5] = 0.8 * ratio * m * 0.6;
    ma[1][5] = ma[5][1] = 0.05 * coupling * m;
    ma[2][4] = ma[4][2] = -0.04 * coupling * m;
    ma[1][3] = ma[3][1] = -0.02 * coupling * m;
}

static void sample_ma(double ma[6][6], double m, double ratio) { sample_ma_c(ma, m, ratio, 1.0); }

static ssMassProps sample_mp(void)
{
    ssMassProps mp = {570.0, {0.03, 0.002, 0.025}, {{14.0, 0.3, -0.8}, {0.3, 420.0, 1.1}, {-0.8, 1.1, 425.0}}};
    return mp;
}

/* power iteration on M_E^-1 M_res built independently (explicit 6x6 inverse by Gauss-Jordan) */
static double power_rho(const ssAddedMassSplit *s)
{
    double M[6][12] = {{0}}, A[6][6], v[6], w[6];
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 6; j++) M[i][j] = 0.0;
        M[i][6 + i] = 1.0;
    }
    for (int i = 0; i < 3; i++) {
        M[i][i] = s->engine_mass;
        for (int j = 0; j < 3; j++) M[3 + i][3 + j] = s->engine_inertia[i][j];
    }
    for (int c = 0; c < 6; c++) {
        int p = c;
        for (int r = c + 1; r < 6; r++)
            if (fabs(M[r][c]) > fabs(M[p][c])) p = r;
        for (int k = 0; k < 12; k++) {
            double t = M[c][k];
            M[c][k] = M[p][k];
            M[p][k] = t;
        }
        double piv = M[c][c];
        for (int k = 0; k < 12; k++) M[c][k] /= piv;
        for (int r = 0; r < 6; r++)
            if (r != c) {
                double f = M[r][c];
                for (int k = 0; k < 12; k++) M[r][k] -= f * M[c][k];
            }
    }
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double s2 = 0;
            for (int k = 0; k < 6; k++) s2 += M[i][6 + k] * s->m_res[k][j];
            A[i][j] = s2;
        }
    /* power iteration on A^2 (eigenvalues of A are real; +-rho would alternate on A) */
    for (int i = 0; i < 6; i++) v[i] = 1.0 + 0.1 * i;
    double lam = 0;
    for (int it = 0; it < 5000; it++) {
        double t[6];
        for (int i = 0; i < 6; i++) {
            t[i] = 0;
            for (int j = 0; j < 6; j++) t[i] += A[i][j] * v[j];
        }
        for (int i = 0; i < 6; i++) {
            w[i] = 0;
            for (int j = 0; j < 6; j++) w[i] += A[i][j] * t[j];
        }
        double n = 0;
        for (int i = 0; i < 6; i++) n += w[i] * w[i];
        n = sqrt(n);
        double nv = 0;
        for (int i = 0; i < 6; i++) nv += v[i] * v[i];
        lam = n / sqrt(nv);
        for (int i = 0; i < 6; i++) v[i] = w[i] / n;
    }
    return sqrt(lam);
}

static void test_split(void)
{
    ssMassProps mp = sample_mp();
    double ma[6][6];
    sample_ma(ma, mp.mass, 1.0);
    ssAddedMassSplit s;
    ssError err = {0};
    SS_CHECK_EQ_INT("split", SS_OK, ss_added_mass_split(&mp, SS_CONST_M6(ma), SS_ADDED_MASS_SPLIT, 1.0, &s, &err));
    /* the linear block is unchanged by the transfer */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) SS_CHECK_NEAR("linear block invariant", ma[i][j], s.ma_g[i][j], 1e-12);
    /* kinetic energy is the same about O and about G: nu_O = H nu_G */
    double nug[6], nuo[6], r[3] = {mp.com[0], mp.com[1], mp.com[2]}, t[3];
    for (int i = 0; i < 6; i++) nug[i] = urand();
    cross(r, nug + 3, t); /* v_O = v_G - w x r = v_G + r x w */
    for (int i = 0; i < 3; i++) {
        nuo[i] = nug[i] + t[i];
        nuo[3 + i] = nug[3 + i];
    }
    double To = 0, Tg = 0;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            To += 0.5 * nuo[i] * ma[i][j] * nuo[j];
            Tg += 0.5 * nug[i] * s.ma_g[i][j] * nug[j];
        }
    SS_CHECK_NEAR("added-mass kinetic energy about O = about G", To, Tg, 1e-12 * fabs(To));
    SS_CHECK_NEAR("alpha = (lmin + lmax)/2", 0.5 * (s.lin_eig[0] + s.lin_eig[2]), s.alpha, 1e-12);
    double lb0[9], le0[3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) lb0[i * 3 + j] = ma[i][j];
    ss_sym_eigenvalues(3, lb0, le0);
    for (int i = 0; i < 3; i++) /* the split's closed-form eigenvalues against Jacobi */
        SS_CHECK_NEAR("linear-block eigenvalues (closed form vs Jacobi, kg)", le0[i], s.lin_eig[i], 1e-9 * le0[2]);
    SS_CHECK_NEAR("engine mass", mp.mass + s.alpha, s.engine_mass, 1e-12);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            SS_CHECK_NEAR("engine inertia = I_G + A_rot", mp.inertia[i][j] + s.ma_g[3 + i][3 + j], s.engine_inertia[i][j], 1e-12);
            SS_CHECK_NEAR("residual rotational block is zero", 0.0, s.m_res[3 + i][3 + j], 1e-12);
        }
    double lb[9], le[3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) lb[i * 3 + j] = s.m_res[i][j];
    ss_sym_eigenvalues(3, lb, le);
    SS_CHECK_NEAR("residual linear block symmetric about 0 (min = -max)", -le[2], le[0], 1e-9);
    double rho = ss_added_mass_spectral_radius(&s), rho_p = power_rho(&s);
    printf("split (A/m = 1): alpha = %.2f kg (eig %.2f..%.2f), rho = %.6f (power iteration %.6f)\n", s.alpha, s.lin_eig[0], s.lin_eig[2], rho, rho_p);
    SS_CHECK_NEAR("spectral radius vs independent power iteration", rho_p, rho, 1e-6);
    SS_CHECK("split: rho < 1", rho < 1.0);
    /* the classic explicit scheme at A/m = 5: rho > 1 (it diverges); the split keeps rho < 1 */
    sample_ma(ma, mp.mass, 5.0);
    ssAddedMassSplit e5, s5, s30, b30;
    ss_added_mass_split(&mp, SS_CONST_M6(ma), SS_ADDED_MASS_EXPLICIT, 1.0, &e5, &err);
    ss_added_mass_split(&mp, SS_CONST_M6(ma), SS_ADDED_MASS_SPLIT, 1.0, &s5, &err);
    double re5 = ss_added_mass_spectral_radius(&e5), rs5 = ss_added_mass_spectral_radius(&s5);
    SS_CHECK("explicit scheme at A/m = 5 has rho > 1", re5 > 1.0);
    SS_CHECK("split at A/m = 5 has rho < 1", rs5 < 1.0);
    SS_CHECK_NEAR("power iteration agrees (explicit, A/m = 5)", power_rho(&e5), re5, 1e-6 * re5);
    /* A/m = 30: the plain split is pushed past 1 by the coupling the transfer to the COM creates
     * (A_ll S(r_G): sway-roll with the COM 2.5 cm below the axis and a small roll inertia) */
    sample_ma(ma, mp.mass, 30.0);
    ss_added_mass_split(&mp, SS_CONST_M6(ma), SS_ADDED_MASS_SPLIT, 1.0, &s30, &err);
    double rs30 = ss_added_mass_spectral_radius(&s30), rb_pred, scale = ss_added_mass_balance_scale(&s30, &rb_pred);
    ss_added_mass_split(&mp, SS_CONST_M6(ma), SS_ADDED_MASS_SPLIT, scale, &b30, &err);
    double rb30 = ss_added_mass_spectral_radius(&b30);
    printf("split: rho explicit(A/m=5) = %.3f, split(A/m=5) = %.3f, split(A/m=30) = %.3f, balanced(A/m=30) = %.3f (scale %.3f; predicted %.3f)\n",
           re5, rs5, rs30, rb30, scale, rb_pred);
    SS_CHECK("plain split at A/m = 30 with the COM off the axis: rho >= 1 detected", rs30 >= 1.0);
    SS_CHECK("balanced split at A/m = 30: rho < 1", rb30 < 1.0);
    SS_CHECK_NEAR("balanced rho = (mu_max - mu_min)/(mu_max + mu_min)", rb_pred, rb30, 1e-9);
    SS_CHECK_NEAR("power iteration agrees (balanced)", power_rho(&b30), rb30, 1e-6);
    /* a second balancing changes nothing (it is the optimum of the shape) */
    double again = ss_added_mass_balance_scale(&b30, NULL);
    SS_CHECK_NEAR("balancing is idempotent", scale, again, 1e-9 * scale);
    /* no coupling (COM on O, diagonal M_A): balancing leaves docs/physics-model.md §9's split exactly */
    ssMassProps m0 = mp;
    m0.com[0] = m0.com[1] = m0.com[2] = 0.0;
    m0.inertia[0][1] = m0.inertia[1][0] = m0.inertia[0][2] = m0.inertia[2][0] = m0.inertia[1][2] = m0.inertia[2][1] = 0.0;
    sample_ma_c(ma, mp.mass, 30.0, 0.0);
    ssAddedMassSplit d30;
    ss_added_mass_split(&m0, SS_CONST_M6(ma), SS_ADDED_MASS_SPLIT, 1.0, &d30, &err);
    double rd, sd = ss_added_mass_balance_scale(&d30, &rd);
    printf("split: decoupled body at A/m = 30: rho = %.4f, balance scale %.15f\n", ss_added_mass_spectral_radius(&d30), sd);
    SS_CHECK_NEAR("decoupled: balance scale = 1 (docs/physics-model.md §9 split is optimal)", 1.0, sd, 1e-12);
    SS_CHECK_NEAR("decoupled: rho = (l_max - l_min)/(2m + l_min + l_max)",
                  (d30.lin_eig[2] - d30.lin_eig[0]) / (2.0 * m0.mass + d30.lin_eig[0] + d30.lin_eig[2]), ss_added_mass_spectral_radius(&d30), 1e-12);
    SS_CHECK_EQ_INT("bad scale rejected", SS_ERR_INVALID, ss_added_mass_split(&mp, SS_CONST_M6(ma), SS_ADDED_MASS_SPLIT, 0.0, &d30, &err));
    SS_CHECK("field added_mass.scale", strcmp(err.field, "added_mass.scale") == 0);
    sample_ma(ma, mp.mass, 30.0);
    /* bad added mass */
    ma[1][2] = 1.0;
    SS_CHECK_EQ_INT("asymmetric M_A rejected", SS_ERR_INVALID, ss_added_mass_split(&mp, SS_CONST_M6(ma), SS_ADDED_MASS_SPLIT, 1.0, &s, &err));
    SS_CHECK("field added_mass", strcmp(err.field, "added_mass") == 0);
    ma[1][2] = NAN;
    SS_CHECK_EQ_INT("NaN M_A rejected", SS_ERR_INVALID, ss_added_mass_split(&mp, SS_CONST_M6(ma), SS_ADDED_MASS_SPLIT, 1.0, &s, &err));
}

/* Solves A x = b, 6x6, Gaussian elimination with partial pivoting. */
static void solve6(double A[6][6], double b[6], double x[6])
{
    for (int c = 0; c < 6; c++) {
        int p = c;
        for (int r = c + 1; r < 6; r++)
            if (fabs(A[r][c]) > fabs(A[p][c])) p = r;
        for (int k = 0; k < 6; k++) {
            double t = A[c][k];
            A[c][k] = A[p][k];
            A[p][k] = t;
        }
        double t = b[c];
        b[c] = b[p];
        b[p] = t;
        for (int r = c + 1; r < 6; r++) {
            double f = A[r][c] / A[c][c];
            for (int k = c; k < 6; k++) A[r][k] -= f * A[c][k];
            b[r] -= f * b[c];
        }
    }
    for (int i = 5; i >= 0; i--) {
        double s = b[i];
        for (int k = i + 1; k < 6; k++) s -= A[i][k] * x[k];
        x[i] = s / A[i][i];
    }
}

/* The engine wrench: an ideal Newton-Euler engine of the inflated body (mass m_E, inertia I_E
 * about G) receiving it, with the residual fed the true acceleration, must produce exactly the
 * reference equation's acceleration (M_RB + M_A) nu_dot = tau - C_RB(nu) nu (about O). */
static void test_wrench(void)
{
    double worst = 0.0;
    for (int trial = 0; trial < 20; trial++) {
        ssMassProps mp = sample_mp();
        for (int i = 0; i < 3; i++) mp.com[i] += 0.05 * urand();
        double ma[6][6];
        sample_ma(ma, mp.mass, trial < 10 ? 1.0 : 30.0);
        for (int variant = 0; variant < 3; variant++) { /* split, explicit, balanced split */
            const int scheme = variant == 1 ? SS_ADDED_MASS_EXPLICIT : SS_ADDED_MASS_SPLIT;
            static ssLoads L;
            memset(&L, 0, sizeof L);
            L.mass = mp;
            ss_massprops_mrb(&mp, L.mrb);
            memcpy(L.ma, ma, sizeof ma);
            for (int i = 0; i < 6; i++) L.tau_ext[i] = 100.0 * urand();
            double nu[6];
            for (int i = 0; i < 6; i++) nu[i] = 1.5 * urand();
            /* reference acceleration about O; C_RB nu in the Kirchhoff form */
            double p[6] = {0}, c[6], M[6][6], rhs[6], nd[6];
            for (int i = 0; i < 6; i++)
                for (int j = 0; j < 6; j++) p[i] += L.mrb[i][j] * nu[j];
            double a1[3], a2[3], a3[3];
            cross(nu + 3, p, a1);
            cross(nu + 3, p + 3, a2);
            cross(nu, p, a3);
            for (int i = 0; i < 3; i++) {
                c[i] = a1[i];
                c[3 + i] = a2[i] + a3[i];
            }
            for (int i = 0; i < 6; i++) {
                rhs[i] = L.tau_ext[i] - c[i];
                for (int j = 0; j < 6; j++) M[i][j] = L.mrb[i][j] + ma[i][j];
            }
            solve6(M, rhs, nd);
            ssAddedMassSplit s;
            ss_added_mass_split(&mp, SS_CONST_M6(ma), (ssAddedMassScheme)scheme, 1.0, &s, NULL);
            if (variant == 2) ss_added_mass_split(&mp, SS_CONST_M6(ma), SS_ADDED_MASS_SPLIT, ss_added_mass_balance_scale(&s, NULL), &s, NULL);
            double F[3], T[3];
            ss_adapter_engine_wrench(&L, &s, nu, nd, F, T);
            /* the engine: m_E (v_G' + w x v_G) = F, I_E w' + w x I_E w = T */
            const double *w = nu + 3, *r = mp.com;
            double wxr[3], vg[3], wxv[3], Iw[3], wxIw[3], wd[3], vgd[3], rhs3[3];
            cross(w, r, wxr);
            for (int i = 0; i < 3; i++) vg[i] = nu[i] + wxr[i];
            cross(w, vg, wxv);
            for (int i = 0; i < 3; i++) vgd[i] = F[i] / s.engine_mass - wxv[i];
            for (int i = 0; i < 3; i++) Iw[i] = s.engine_inertia[i][0] * w[0] + s.engine_inertia[i][1] * w[1] + s.engine_inertia[i][2] * w[2];
            cross(w, Iw, wxIw);
            for (int i = 0; i < 3; i++) rhs3[i] = T[i] - wxIw[i];
            double I6[6][6] = {{0}}, b6[6] = {0}, x6[6];
            for (int i = 0; i < 3; i++) {
                b6[i] = rhs3[i];
                for (int j = 0; j < 3; j++) I6[i][j] = s.engine_inertia[i][j];
                I6[3 + i][3 + i] = 1.0;
            }
            solve6(I6, b6, x6);
            for (int i = 0; i < 3; i++) wd[i] = x6[i];
            /* back to O: v_O' = v_G' - w' x r */
            double wdxr[3];
            cross(wd, r, wdxr);
            for (int i = 0; i < 3; i++) {
                worst = fmax(worst, fabs((vgd[i] - wdxr[i]) - nd[i]) / (1.0 + fabs(nd[i])));
                worst = fmax(worst, fabs(wd[i] - nd[3 + i]) / (1.0 + fabs(nd[3 + i])));
            }
        }
    }
    printf("wrench: engine of the inflated body reproduces the reference acceleration to %.2g (relative)\n", worst);
    SS_CHECK_NEAR("engine acceleration = reference acceleration", 0.0, worst, 1e-10);
}

/* nu_dot from two samples: a steady turn (constant body velocity and rate) has nu_dot = 0, a
 * straight acceleration has nu_dot = a; the estimate is first order in dt. */
static void test_nu_dot(void)
{
    const double nu[6] = {1.0, 0.2, -0.1, 0.05, -0.1, 0.3};
    double worst = 0.0;
    for (int k = 0; k < 2; k++) {
        double dt = k ? 1e-4 : 1e-3;
        /* exact attitude at 0 and dt for constant body rate w: R(t) = R0 exp(S(w) t) */
        double q0[4] = {0.9, 0.1, 0.3, -0.2}, n = 0, q1[4];
        for (int i = 0; i < 4; i++) n += q0[i] * q0[i];
        for (int i = 0; i < 4; i++) q0[i] /= sqrt(n);
        double wn = sqrt(nu[3] * nu[3] + nu[4] * nu[4] + nu[5] * nu[5]), h = 0.5 * wn * dt;
        double dq[4] = {cos(h), sin(h) * nu[3] / wn, sin(h) * nu[4] / wn, sin(h) * nu[5] / wn};
        q1[0] = q0[0] * dq[0] - q0[1] * dq[1] - q0[2] * dq[2] - q0[3] * dq[3];
        q1[1] = q0[0] * dq[1] + q0[1] * dq[0] + q0[2] * dq[3] - q0[3] * dq[2];
        q1[2] = q0[0] * dq[2] - q0[1] * dq[3] + q0[2] * dq[0] + q0[3] * dq[1];
        q1[3] = q0[0] * dq[3] + q0[1] * dq[2] - q0[2] * dq[1] + q0[3] * dq[0];
        double R0[3][3], R1[3][3], v0[3], v1[3], w0[3], w1[3], nd[6];
        ss_quat_to_matrix(q0, R0);
        ss_quat_to_matrix(q1, R1);
        for (int i = 0; i < 3; i++) {
            v0[i] = R0[i][0] * nu[0] + R0[i][1] * nu[1] + R0[i][2] * nu[2];
            v1[i] = R1[i][0] * nu[0] + R1[i][1] * nu[1] + R1[i][2] * nu[2];
            w0[i] = R0[i][0] * nu[3] + R0[i][1] * nu[4] + R0[i][2] * nu[5];
            w1[i] = R1[i][0] * nu[3] + R1[i][1] * nu[4] + R1[i][2] * nu[5];
        }
        ss_adapter_nu_dot(SS_CONST_M3(R1), nu, v0, w0, v1, w1, dt, nd);
        double e = 0;
        for (int i = 0; i < 6; i++) e = fmax(e, fabs(nd[i]));
        printf("nu_dot: steady turn, dt = %g s: |nu_dot| = %.3g (exact 0)\n", dt, e);
        if (k == 0) worst = e;
        else SS_CHECK("nu_dot error falls ~linearly with dt", e < 0.2 * worst);
        SS_CHECK_NEAR("steady turn: nu_dot ~ 0", 0.0, e, 1e-3);
    }
}

/* The shared per-step helpers of both adapters: the mass target (a reused M_A gives bitwise
 * the values of a fresh split), the step wrench (= engine wrench rotated to the engine world,
 * history updated, non-finite refused), and the sampled timing (clock reads taken off,
 * preemption outliers dropped). */
static void test_step_helpers(void)
{
    ssError err = {0};
    ssWorldFrame f = {2, 1, 0.0}; /* z up */
    ssFrameMap map;
    SS_CHECK_EQ_INT("map", SS_OK, ss_frame_map_init(&map, &f, 0.0, &err));
    ssMassProps mp = sample_mp();
    double ma[6][6];
    sample_ma(ma, mp.mass, 5.0);
    ssEngineMass a, b, c;
    SS_CHECK_EQ_INT("target", SS_OK, ss_adapter_mass_target(&map, &mp, SS_CONST_M6(ma), SS_ADDED_MASS_SPLIT, 1.0, NULL, &a, &err));
    SS_CHECK("unchanged: same inputs", ss_adapter_mass_unchanged(&a, &mp, SS_CONST_M6(ma), 1.0));
    SS_CHECK("changed: other scale", !ss_adapter_mass_unchanged(&a, &mp, SS_CONST_M6(ma), 1.5));
    ssMassProps mp2 = mp;
    mp2.mass *= 0.97;
    mp2.com[0] += 0.013;
    mp2.inertia[0][1] = mp2.inertia[1][0] = mp2.inertia[0][1] + 0.002;
    SS_CHECK("changed: other mass", !ss_adapter_mass_unchanged(&a, &mp2, SS_CONST_M6(ma), 1.0));
    SS_CHECK_EQ_INT("target reused", SS_OK, ss_adapter_mass_target(&map, &mp2, SS_CONST_M6(ma), SS_ADDED_MASS_SPLIT, 1.0, &a, &b, &err));
    SS_CHECK_EQ_INT("target fresh", SS_OK, ss_adapter_mass_target(&map, &mp2, SS_CONST_M6(ma), SS_ADDED_MASS_SPLIT, 1.0, NULL, &c, &err));
    SS_CHECK("reused M_A: bitwise the fresh split", memcmp(&b.split, &c.split, sizeof b.split) == 0);
    SS_CHECK("reused M_A: bitwise the fresh tensor", memcmp(b.inertia_b, c.inertia_b, sizeof b.inertia_b) == 0);
    ssAddedMassSplit ref;
    ss_added_mass_split(&mp2, SS_CONST_M6(ma), SS_ADDED_MASS_SPLIT, 1.0, &ref, &err);
    SS_CHECK("target split = ss_added_mass_split", memcmp(&ref, &c.split, sizeof ref) == 0);
    double ma_bad[6][6];
    memcpy(ma_bad, ma, sizeof ma);
    ma_bad[0][4] += 1.0; /* not symmetric: a new M_A is validated again */
    SS_CHECK_EQ_INT("new M_A validated", SS_ERR_INVALID, ss_adapter_mass_target(&map, &mp2, SS_CONST_M6(ma_bad), SS_ADDED_MASS_SPLIT, 1.0, &a, &b, &err));

    /* the step wrench */
    static ssLoads L;
    memset(&L, 0, sizeof L);
    L.mass = mp2;
    memcpy(L.ma, ma, sizeof ma);
    for (int i = 0; i < 6; i++) L.tau_ext[i] = 50.0 * urand();
    double x[13];
    random_state(x);
    x[10] = x[11] = x[12] = 0.0; /* no rotation: the surge acceleration below is exactly 10 */
    ssAdapterHistory h;
    memset(&h, 0, sizeof h);
    double nd[6], F[3], T[3];
    SS_CHECK_EQ_INT("wrench", SS_OK, ss_adapter_step_wrench(&map, &L, &c.split, x, NULL, 1e-3, 0.0, &h, nd, F, T, &err));
    double fb[3], tb[3], R[3][3], fn[3], tn[3], fe[3], te[3], zero[6] = {0};
    ss_adapter_engine_wrench(&L, &c.split, x + 7, zero, fb, tb);
    ss_quat_to_matrix(x + 3, R);
    for (int i = 0; i < 3; i++) {
        fn[i] = R[i][0] * fb[0] + R[i][1] * fb[1] + R[i][2] * fb[2];
        tn[i] = R[i][0] * tb[0] + R[i][1] * tb[1] + R[i][2] * tb[2];
    }
    ss_frame_vec_from_ned(&map, fn, fe);
    ss_frame_vec_from_ned(&map, tn, te);
    for (int i = 0; i < 3; i++) {
        SS_CHECK_NEAR("step wrench force = rotated engine wrench", fe[i], F[i], 1e-12 * (1.0 + fabs(fe[i])));
        SS_CHECK_NEAR("step wrench torque = rotated engine wrench", te[i], T[i], 1e-12 * (1.0 + fabs(te[i])));
        SS_CHECK_NEAR("no history: zero acceleration", 0.0, nd[i], 0.0);
    }
    SS_CHECK("history recorded", h.have_prev && h.dt_prev == 1e-3);
    double x2[13];
    memcpy(x2, x, sizeof x);
    x2[7] += 0.01; /* surge up by 0.01 m/s in 1 ms: ~10 m/s^2 */
    SS_CHECK_EQ_INT("wrench 2", SS_OK, ss_adapter_step_wrench(&map, &L, &c.split, x2, NULL, 1e-3, 1e-3, &h, nd, F, T, &err));
    SS_CHECK_NEAR("backward-difference surge acceleration", 10.0, nd[0], 1e-9);
    SS_CHECK_NEAR("backward-difference sway acceleration", 0.0, nd[1], 1e-9);
    ssAdapterHistory h_before = h;
    L.tau_ext[2] = NAN;
    SS_CHECK_EQ_INT("non-finite wrench refused", SS_ERR_NUMERIC, ss_adapter_step_wrench(&map, &L, &c.split, x2, NULL, 1e-3, 2e-3, &h, nd, F, T, &err));
    SS_CHECK("message names the wrench", strstr(err.message, "not finite") != NULL);
    SS_CHECK("history unchanged on error", memcmp(&h, &h_before, sizeof h) == 0);

    /* sampled timing: 100 timed steps of 1 us (0.6 us load path) with 30 ns clock reads, one
     * preempted by 5 ms; 700 steps in all */
    ssAdapterTiming tm;
    memset(&tm, 0, sizeof tm);
    tm.clock_read = 30e-9;
    for (int i = 0; i < 100; i++) ss_adapter_timing_add(&tm, (i == 50 ? 5e-3 : 0.0) + 1e-6, 0.6e-6);
    double ad = 0.0, mo = 0.0;
    ss_adapter_timing_estimate(&tm, 700, &ad, &mo);
    SS_CHECK_EQ_INT("preempted sample dropped", 1, tm.own_dropped);
    SS_CHECK_NEAR("load path estimate, s", 700 * 0.6e-6, mo, 1e-12);
    SS_CHECK_NEAR("adapter estimate: own cost 0.34 us per step, s", 700 * (0.6e-6 + 0.34e-6), ad, 1e-12);
}

/* ss_quat_from_matrix (subsim/quat.h): the inverse of ss_quat_to_matrix up to the sign, unit
 * length, the pivot's component positive; the half turns take the axis pivots. */
static void test_quat_from_matrix(void)
{
    double worst = 0, worst_n = 0;
    int sign_ok = 1;
    for (int trial = 0; trial < 1000; trial++) {
        double x[13], R[3][3], q[4];
        random_state(x);
        ss_quat_to_matrix(x + 3, R);
        ss_quat_from_matrix(SS_CONST_M3(R), q);
        worst = fmax(worst, quat_dist(x + 3, q));
        worst_n = fmax(worst_n, fabs(sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1.0));
        const double tr = R[0][0] + R[1][1] + R[2][2];
        if (tr >= R[0][0] && tr >= R[1][1] && tr >= R[2][2]) sign_ok &= q[0] > 0.0;
    }
    printf("quat_from_matrix: 1000 random rotations: 1 - |q.q'| %.2g, | |q| - 1 | %.2g\n", worst, worst_n);
    SS_CHECK_NEAR("matrix -> quaternion inverts ss_quat_to_matrix", 0.0, worst, 1e-15);
    SS_CHECK_NEAR("unit quaternion", 0.0, worst_n, 1e-15);
    SS_CHECK("w > 0 when the trace is the largest pivot", sign_ok);
    const double X[3][3] = {{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}, Z[3][3] = {{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}};
    double qx[4], qz[4], qi[4];
    ss_quat_from_matrix(X, qx);
    ss_quat_from_matrix(Z, qz);
    ss_quat_from_matrix((const double[3][3]){{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, qi);
    SS_CHECK("half turn about x = (0, 1, 0, 0)", qx[0] == 0.0 && qx[1] == 1.0 && qx[2] == 0.0 && qx[3] == 0.0);
    SS_CHECK("half turn about z = (0, 0, 0, 1)", qz[0] == 0.0 && qz[1] == 0.0 && qz[2] == 0.0 && qz[3] == 1.0);
    SS_CHECK("identity = (1, 0, 0, 0)", qi[0] == 1.0 && qi[1] == 0.0 && qi[2] == 0.0 && qi[3] == 0.0);
}

int main(void)
{
    test_frames_roundtrip();
    test_frames_meaning();
    test_validation();
    test_eigen();
    test_split();
    test_wrench();
    test_nu_dot();
    test_step_helpers();
    test_quat_from_matrix();
    return ss_test_finish("adapter");
}
