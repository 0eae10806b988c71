/* The engine-independent part of the engine adapters: frame mapping, the added-mass split, the
 * engine wrench, validation. See subsim/adapter.h for every convention and formula. */
#include "subsim/adapter.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "error_internal.h"
#include "ss_math.h"

/* ---- small quaternion helpers (w, x, y, z) -------------------------------------------------- */

static void quat_normalise(double q[4])
{
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (n > 0.0)
        for (int i = 0; i < 4; i++) q[i] /= n;
}

/* ---- frames ------------------------------------------------------------------------------- */

ssWorldFrame ss_default_world_frame(void)
{
    ssWorldFrame f;
    memset(&f, 0, sizeof f);
    f.up_axis = 2;
    f.up_sign = 1;
    f.sea_level = 0.0;
    return f;
}

ssStatus ss_frame_map_init(ssFrameMap *map, const ssWorldFrame *frame, double ned_sea_z,
                           ssError *err)
{
    if (!map || !frame)
        return ss_error_set(err, SS_ERR_INVALID, "frame", "no frame (NULL argument)");
    if (frame->up_axis < 0 || frame->up_axis > 2)
        return ss_error_set(err, SS_ERR_INVALID, "frame.up_axis",
                            "frame.up_axis = %d: expected 0 (x), 1 (y) or 2 (z)", frame->up_axis);
    if (frame->up_sign != 1 && frame->up_sign != -1)
        return ss_error_set(err, SS_ERR_INVALID, "frame.up_sign",
                            "frame.up_sign = %d: expected +1 or -1", frame->up_sign);
    if (!isfinite(frame->sea_level))
        return ss_error_set(err, SS_ERR_INVALID, "frame.sea_level",
                            "frame.sea_level = %g m: expected a finite height", frame->sea_level);
    if (!isfinite(ned_sea_z))
        return ss_error_set(err, SS_ERR_INVALID, "ned_sea_z",
                            "ned_sea_z = %g m: expected a finite NED z of the sea", ned_sea_z);
    memset(map, 0, sizeof *map);
    map->frame = *frame;
    const int k = frame->up_axis, i = (k + 1) % 3, j = (k + 2) % 3;
    const double s = (double)frame->up_sign;
    map->C[0][i] = 1.0;   /* north = +e_i */
    map->C[1][j] = -s;    /* east  = -s e_j */
    map->C[2][k] = -s;    /* down  = -s e_k = -up */
    ss_quat_from_matrix(SS_CM3(map->C), map->c_quat);
    /* z_ned = -up.p + o_z; the sea (up.p = sea_level) at ned_sea_z */
    map->origin[2] = ned_sea_z + frame->sea_level;
    return SS_OK;
}

void ss_frame_vec_to_ned(const ssFrameMap *map, const double v[3], double out[3])
{
    if (!map || !v || !out) return;
    ss_m3_mulv(SS_CM3(map->C), v, out);
}

void ss_frame_vec_from_ned(const ssFrameMap *map, const double v[3], double out[3])
{
    if (!map || !v || !out) return;
    ss_m3_tmulv(SS_CM3(map->C), v, out);
}

void ss_frame_pos_to_ned(const ssFrameMap *map, const double p[3], double out[3])
{
    if (!map || !p || !out) return;
    ss_m3_mulv(SS_CM3(map->C), p, out);
    for (int i = 0; i < 3; i++) out[i] += map->origin[i];
}

void ss_frame_pos_from_ned(const ssFrameMap *map, const double p[3], double out[3])
{
    if (!map || !p || !out) return;
    double d[3] = {p[0] - map->origin[0], p[1] - map->origin[1], p[2] - map->origin[2]};
    ss_m3_tmulv(SS_CM3(map->C), d, out);
}

/* C is a signed permutation with det +1 (the engine's axes are the world's, relabelled), so the
 * conjugation c q c* of a quaternion keeps w and maps its vector part by C: exact, no renormalising */
void ss_frame_quat_to_ned(const ssFrameMap *map, const double qe[4], double qn[4])
{
    if (!map || !qe || !qn) return;
    qn[0] = qe[0];
    ss_m3_mulv(SS_CM3(map->C), qe + 1, qn + 1);
}

void ss_frame_quat_from_ned(const ssFrameMap *map, const double qn[4], double qe[4])
{
    if (!map || !qn || !qe) return;
    qe[0] = qn[0];
    ss_m3_tmulv(SS_CM3(map->C), qn + 1, qe + 1);
}

void ss_frame_rot_body_to_ned(const ssFrameMap *map, const double Re[3][3], double Rn[3][3])
{
    if (!map || !Re || !Rn) return;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            Rn[i][j] = map->C[i][0] * Re[0][j] + map->C[i][1] * Re[1][j] + map->C[i][2] * Re[2][j];
}

void ss_frame_tensor_from_frd(const ssFrameMap *map, const double I[3][3], double out[3][3])
{
    if (!map || !I || !out) return;
    /* C^T I C with C a signed permutation: engine axis a is world axis r(a) with sign g(a), so
     * out[a][b] = g(a) g(b) I[r(a)][r(b)] (exact, no products) */
    int r[3] = {0, 0, 0};
    double g[3] = {0.0, 0.0, 0.0};
    for (int a = 0; a < 3; a++)
        for (int k = 0; k < 3; k++)
            if (map->C[k][a] != 0.0) {
                r[a] = k;
                g[a] = map->C[k][a];
            }
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) out[a][b] = g[a] * g[b] * I[r[a]][r[b]];
}

void ss_frame_state_from_engine(const ssFrameMap *map, const ssEngineBody *eb,
                                const double p_frd[3], double x[13])
{
    if (!map || !eb || !p_frd || !x) return;
    /* everything in NED: the engine's C maps vectors, and R_ned = C R_e C^T, so the engine-world
     * lever R_e C^T p of the point P is C^T (R_ned p) and one rotation matrix serves */
    double qn[4], Rn[3][3], r_n[3], p_n[3], v_pn[3], w_n[3], wxr[3], v_on[3];
    double qe[4] = {eb->quat[0], eb->quat[1], eb->quat[2], eb->quat[3]};
    quat_normalise(qe);
    ss_frame_quat_to_ned(map, qe, qn);
    ss_quat_to_matrix(qn, Rn);
    ss_m3_mulv(SS_CM3(Rn), p_frd, r_n);        /* O -> P, NED */
    ss_frame_pos_to_ned(map, eb->pos, p_n);    /* P, NED */
    for (int i = 0; i < 3; i++) x[i] = p_n[i] - r_n[i];
    for (int i = 0; i < 4; i++) x[3 + i] = qn[i];
    ss_frame_vec_to_ned(map, eb->lin_vel, v_pn);
    ss_frame_vec_to_ned(map, eb->ang_vel, w_n);
    ss_v3_cross(w_n, r_n, wxr);
    for (int i = 0; i < 3; i++) v_on[i] = v_pn[i] - wxr[i];
    ss_m3_tmulv(SS_CM3(Rn), v_on, x + 7);
    ss_m3_tmulv(SS_CM3(Rn), w_n, x + 10);
}

void ss_frame_state_to_engine(const ssFrameMap *map, const double x[13], const double p_frd[3],
                              ssEngineBody *eb)
{
    if (!map || !x || !p_frd || !eb) return;
    double qn[4] = {x[3], x[4], x[5], x[6]}, Rn[3][3], Re[3][3], pb[3], r_w[3], o_e[3];
    double v_on[3], w_n[3], v_oe[3], w_x_r[3];
    quat_normalise(qn);
    ss_quat_to_matrix(qn, Rn);
    ss_frame_quat_from_ned(map, qn, eb->quat);
    ss_quat_to_matrix(eb->quat, Re);
    ss_frame_vec_from_ned(map, p_frd, pb);
    ss_m3_mulv(SS_CM3(Re), pb, r_w);
    ss_frame_pos_from_ned(map, x, o_e);
    for (int i = 0; i < 3; i++) eb->pos[i] = o_e[i] + r_w[i];
    ss_m3_mulv(SS_CM3(Rn), x + 7, v_on);
    ss_m3_mulv(SS_CM3(Rn), x + 10, w_n);
    ss_frame_vec_from_ned(map, v_on, v_oe);
    ss_frame_vec_from_ned(map, w_n, eb->ang_vel);
    ss_v3_cross(eb->ang_vel, r_w, w_x_r);
    for (int i = 0; i < 3; i++) eb->lin_vel[i] = v_oe[i] + w_x_r[i];
}

/* ---- validation ---------------------------------------------------------------------------- */

/* Cholesky of a symmetric n x n (n <= 6) matrix (lower triangle used); returns 0 if a pivot is
 * <= floor, with *bad_k the failing index (1-based leading minor) and *bad_v the pivot. */
static int cholesky(int n, const double *a, double *l, double floor, int *bad_k, double *bad_v)
{
    for (int i = 0; i < n * n; i++) l[i] = 0.0;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j <= i; j++) {
            double s = a[i * n + j];
            for (int k = 0; k < j; k++) s -= l[i * n + k] * l[j * n + k];
            if (i == j) {
                if (!(s > floor)) {
                    if (bad_k) *bad_k = i + 1;
                    if (bad_v) *bad_v = s;
                    return 0;
                }
                l[i * n + i] = sqrt(s);
            } else {
                l[i * n + j] = s / l[j * n + j];
            }
        }
    }
    return 1;
}

ssStatus ss_massprops_check(const ssMassProps *mp, const char *what, ssError *err)
{
    char f[64];
    if (!what) what = "massprops";
    if (!mp) {
        snprintf(f, sizeof f, "%s", what);
        return ss_error_set(err, SS_ERR_INVALID, f, "%s: no mass properties (NULL)", what);
    }
    if (!(isfinite(mp->mass) && mp->mass > 0.0)) {
        snprintf(f, sizeof f, "%s.mass", what);
        return ss_error_set(err, SS_ERR_INVALID, f, "%s.mass = %g kg: expected a finite mass > 0",
                            what, mp->mass);
    }
    for (int i = 0; i < 3; i++)
        if (!isfinite(mp->com[i])) {
            snprintf(f, sizeof f, "%s.com", what);
            return ss_error_set(err, SS_ERR_INVALID, f, "%s.com[%d] = %g m: expected a finite "
                                "centre of mass", what, i, mp->com[i]);
        }
    /* (the field name is formatted only on failure: this runs every step) */
#define SS_INERTIA_FIELD() snprintf(f, sizeof f, "%s.inertia", what)
    const double(*I)[3] = SS_CM3(mp->inertia);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (!isfinite(I[i][j])) {
                SS_INERTIA_FIELD();
                return ss_error_set(err, SS_ERR_INVALID, f, "%s.inertia[%d][%d] = %g kg m^2: "
                                    "expected a finite tensor", what, i, j, I[i][j]);
            }
    double tr = I[0][0] + I[1][1] + I[2][2];
    if (!(tr > 0.0)) {
        SS_INERTIA_FIELD();
        return ss_error_set(err, SS_ERR_INVALID, f, "%s.inertia: trace %g kg m^2: the tensor is "
                            "not positive definite", what, tr);
    }
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (fabs(I[i][j] - I[j][i]) > 1e-9 * tr) {
                SS_INERTIA_FIELD();
                return ss_error_set(err, SS_ERR_INVALID, f, "%s.inertia is not symmetric: [%d][%d] "
                                    "= %.9g but [%d][%d] = %.9g kg m^2", what, i, j, I[i][j], j, i,
                                    I[j][i]);
            }
    double a[9], l[9], v = 0.0;
    int k = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) a[i * 3 + j] = 0.5 * (I[i][j] + I[j][i]);
    if (!cholesky(3, a, l, 1e-12 * tr, &k, &v)) {
        SS_INERTIA_FIELD();
        return ss_error_set(err, SS_ERR_INVALID, f, "%s.inertia [[%g %g %g] [%g %g %g] [%g %g %g]] "
                            "kg m^2 is not positive definite (Cholesky pivot %d = %g)", what,
                            I[0][0], I[0][1], I[0][2], I[1][0], I[1][1], I[1][2], I[2][0],
                            I[2][1], I[2][2], k, v);
    }
#undef SS_INERTIA_FIELD
    return SS_OK;
}

/* ---- symmetric eigenvalues (cyclic Jacobi) ------------------------------------------------- */

int ss_sym_eigenvalues(int n, const double *a_in, double *eig)
{
    if (n < 1 || n > 6 || !a_in || !eig) return -1;
    double a[36];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) a[i * n + j] = 0.5 * (a_in[i * n + j] + a_in[j * n + i]);
    for (int sweep = 0; sweep < 60; sweep++) {
        double off = 0.0, diag = 0.0;
        for (int i = 0; i < n; i++) {
            diag += a[i * n + i] * a[i * n + i];
            for (int j = i + 1; j < n; j++) off += a[i * n + j] * a[i * n + j];
        }
        if (off <= 1e-32 * diag || off == 0.0) break;
        for (int p = 0; p < n; p++)
            for (int q = p + 1; q < n; q++) {
                double apq = a[p * n + q];
                if (apq == 0.0) continue;
                double theta = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
                double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < n; k++) { /* columns p, q */
                    double akp = a[k * n + p], akq = a[k * n + q];
                    a[k * n + p] = c * akp - s * akq;
                    a[k * n + q] = s * akp + c * akq;
                }
                for (int k = 0; k < n; k++) { /* rows p, q */
                    double apk = a[p * n + k], aqk = a[q * n + k];
                    a[p * n + k] = c * apk - s * aqk;
                    a[q * n + k] = s * apk + c * aqk;
                }
                a[p * n + q] = a[q * n + p] = 0.0;
            }
    }
    for (int i = 0; i < n; i++) eig[i] = a[i * n + i];
    for (int i = 1; i < n; i++) /* insertion sort, ascending */
        for (int j = i; j > 0 && eig[j - 1] > eig[j]; j--) {
            double t = eig[j];
            eig[j] = eig[j - 1];
            eig[j - 1] = t;
        }
    return 0;
}

/* Eigenvalues (ascending) of a symmetric 3x3 in closed form (Smith 1961, trigonometric): ~10x
 * cheaper than Jacobi, used every step for alpha; absolute error ~1e-15 of the matrix scale
 * away from degeneracy, ~1e-8 of it at a double eigenvalue. */
static void sym3_eigenvalues(const double A[3][3], double e[3])
{
    const double p1 = A[0][1] * A[0][1] + A[0][2] * A[0][2] + A[1][2] * A[1][2];
    const double q = (A[0][0] + A[1][1] + A[2][2]) / 3.0;
    const double d0 = A[0][0] - q, d1 = A[1][1] - q, d2 = A[2][2] - q;
    const double p2 = d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1;
    if (!(p2 > 0.0)) { /* a multiple of the identity */
        e[0] = e[1] = e[2] = q;
        return;
    }
    const double p = sqrt(p2 / 6.0);
    /* B = (A - q 1) / p; r = det(B) / 2 */
    const double b00 = d0 / p, b11 = d1 / p, b22 = d2 / p;
    const double b01 = A[0][1] / p, b02 = A[0][2] / p, b12 = A[1][2] / p;
    double r = 0.5 * (b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02) + b02 * (b01 * b12 - b11 * b02));
    r = r < -1.0 ? -1.0 : (r > 1.0 ? 1.0 : r);
    const double phi = acos(r) / 3.0;
    e[2] = q + 2.0 * p * cos(phi);
    e[0] = q + 2.0 * p * cos(phi + 2.0 * SS_PI / 3.0);
    e[1] = 3.0 * q - e[0] - e[2];
    if (e[1] < e[0]) { double t = e[0]; e[0] = e[1]; e[1] = t; }
    if (e[1] > e[2]) { double t = e[2]; e[2] = e[1]; e[1] = t; }
}

/* ---- added-mass split ---------------------------------------------------------------------- */

/* known_lin_eig: NULL, or the eigenvalues of ma's linear block from an earlier split of this
 * very ma (which was then validated): skips the M_A checks and the eigenvalues. */
static ssStatus split_impl(const ssMassProps *mp, const double ma[6][6], ssAddedMassScheme scheme,
                           double scale, const double *known_lin_eig, ssAddedMassSplit *out,
                           ssError *err)
{
    if (!ma || !out) return ss_error_set(err, SS_ERR_INVALID, "added_mass", "%s", !ma ? "the added mass is NULL" : "the output is NULL");
    ssStatus st = ss_massprops_check(mp, "boat", err);
    if (st != SS_OK) return st;
    if (!ma || !out) return ss_error_set(err, SS_ERR_INVALID, "added_mass", "NULL argument");
    if (scheme != SS_ADDED_MASS_SPLIT && scheme != SS_ADDED_MASS_EXPLICIT)
        return ss_error_set(err, SS_ERR_INVALID, "added_mass.scheme",
                            "added-mass scheme %d: expected SPLIT (0) or EXPLICIT (1)", (int)scheme);
    if (!(isfinite(scale) && scale > 0.0))
        return ss_error_set(err, SS_ERR_INVALID, "added_mass.scale",
                            "added-mass engine scale %g: expected a finite factor > 0", scale);
    double ma_max = 0.0;
    for (int i = 0; i < 6 && !known_lin_eig; i++)
        for (int j = 0; j < 6; j++) {
            if (!isfinite(ma[i][j]))
                return ss_error_set(err, SS_ERR_INVALID, "added_mass",
                                    "added_mass[%d][%d] = %g: expected a finite added-mass matrix",
                                    i, j, ma[i][j]);
            if (fabs(ma[i][j]) > ma_max) ma_max = fabs(ma[i][j]);
        }
    for (int i = 0; i < 6 && !known_lin_eig; i++)
        for (int j = i + 1; j < 6; j++)
            if (fabs(ma[i][j] - ma[j][i]) > 1e-9 * ma_max)
                return ss_error_set(err, SS_ERR_INVALID, "added_mass",
                                    "the added-mass matrix is not symmetric: [%d][%d] = %.9g but "
                                    "[%d][%d] = %.9g", i, j, ma[i][j], j, i, ma[j][i]);
    memset(out, 0, sizeof *out);
    out->scheme = scheme;
    out->scale = scale;
    out->rigid = *mp;
    for (int i = 0; i < 3; i++) out->com[i] = mp->com[i];
    /* M_A,G = H^T M_A H, H = [[1, S], [0, 1]], S = S(r_G), in blocks (A = M_ll, B = M_lr,
     * D = M_rr): [[A, A S + B], [(A S + B)^T, S^T A S + S^T B + B^T S + D]] */
    const double *r = mp->com;
    const double S[3][3] = {{0.0, -r[2], r[1]}, {r[2], 0.0, -r[0]}, {-r[1], r[0], 0.0}};
    double AS_B[3][3], StAS_B[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double v = ma[i][3 + j];
            for (int k = 0; k < 3; k++) v += ma[i][k] * S[k][j];
            AS_B[i][j] = v;  /* A S + B */
        }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double v = 0.0;
            for (int k = 0; k < 3; k++) v += S[k][i] * AS_B[k][j];
            StAS_B[i][j] = v; /* S^T (A S + B) */
        }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            out->ma_g[i][j] = 0.5 * (ma[i][j] + ma[j][i]);
            out->ma_g[i][3 + j] = out->ma_g[3 + j][i] = AS_B[i][j];
        }
    for (int i = 0; i < 3; i++)
        for (int j = i; j < 3; j++) {
            /* S^T A S + S^T B + B^T S + D = S^T (A S + B) + (S^T B)^T... symmetrised */
            double bts = 0.0, btsj = 0.0;
            for (int k = 0; k < 3; k++) {
                bts += ma[k][3 + i] * S[k][j];   /* (B^T S)_ij */
                btsj += ma[k][3 + j] * S[k][i];  /* (B^T S)_ji */
            }
            double v = 0.5 * (StAS_B[i][j] + bts + StAS_B[j][i] + btsj) + 0.5 * (ma[3 + i][3 + j] + ma[3 + j][3 + i]);
            out->ma_g[3 + i][3 + j] = out->ma_g[3 + j][3 + i] = v;
        }
    if (known_lin_eig) { /* the linear block does not depend on the COM */
        for (int i = 0; i < 3; i++) out->lin_eig[i] = known_lin_eig[i];
    } else {
        double lin[3][3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) lin[i][j] = out->ma_g[i][j];
        sym3_eigenvalues(SS_CM3(lin), out->lin_eig);
    }
    if (scheme == SS_ADDED_MASS_SPLIT) {
        out->alpha = 0.5 * (out->lin_eig[0] + out->lin_eig[2]);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) out->a_rot[i][j] = out->ma_g[3 + i][3 + j];
    }
    out->engine_mass = scale * (mp->mass + out->alpha);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            out->engine_inertia[i][j] = scale * (mp->inertia[i][j] + out->a_rot[i][j]);
    /* M_res = M_RB,G + M_A,G - M_E (for scale 1 exactly M_A,G - diag(alpha, A_rot)) */
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) out->m_res[i][j] = out->ma_g[i][j];
    for (int i = 0; i < 3; i++) {
        out->m_res[i][i] += mp->mass - out->engine_mass;
        for (int j = 0; j < 3; j++) out->m_res[3 + i][3 + j] += mp->inertia[i][j] - out->engine_inertia[i][j];
    }
    if (scale == 1.0) { /* the same numbers without the round-off of adding and subtracting m */
        for (int i = 0; i < 3; i++) {
            out->m_res[i][i] = out->ma_g[i][i] - out->alpha;
            for (int j = 0; j < 3; j++) out->m_res[3 + i][3 + j] = out->ma_g[3 + i][3 + j] - out->a_rot[i][j];
        }
    }
    ssMassProps eng;
    eng.mass = out->engine_mass;
    for (int i = 0; i < 3; i++) {
        eng.com[i] = mp->com[i];
        for (int j = 0; j < 3; j++) eng.inertia[i][j] = out->engine_inertia[i][j];
    }
    return ss_massprops_check(&eng, "engine", err);
}

ssStatus ss_added_mass_split(const ssMassProps *mp, const double ma[6][6],
                             ssAddedMassScheme scheme, double scale, ssAddedMassSplit *out,
                             ssError *err)
{
    return split_impl(mp, ma, scheme, scale, NULL, out, err);
}

ssStatus ss_adapter_mass_target(const ssFrameMap *map, const ssMassProps *mp,
                                const double ma[6][6], ssAddedMassScheme scheme, double scale,
                                const ssEngineMass *prev, ssEngineMass *out, ssError *err)
{
    if (!map || !mp || !ma || !out)
        return ss_error_set(err, SS_ERR_INVALID, "mass_target", "NULL argument");
    const int reuse = prev && prev->valid && prev->split.scheme == scheme &&
                      memcmp(ma, prev->ma, sizeof prev->ma) == 0;
    ssStatus st = split_impl(mp, ma, scheme, scale, reuse ? prev->split.lin_eig : NULL,
                             &out->split, err);
    if (st != SS_OK) return st;
    double Ib[3][3];
    ss_frame_tensor_from_frd(map, SS_CM3(out->split.engine_inertia), Ib);
    for (int i = 0; i < 3; i++) {
        out->inertia_b[i][i] = Ib[i][i];
        for (int j = i + 1; j < 3; j++)
            out->inertia_b[i][j] = out->inertia_b[j][i] = 0.5 * (Ib[i][j] + Ib[j][i]);
    }
    ss_frame_vec_from_ned(map, mp->com, out->com_b); /* FRD -> engine body axes */
    memcpy(out->ma, ma, sizeof out->ma);
    out->mass = *mp;
    out->valid = 1;
    return SS_OK;
}

int ss_adapter_mass_unchanged(const ssEngineMass *cur, const ssMassProps *mp,
                              const double ma[6][6], double scale)
{
    return cur && mp && ma && cur->valid && cur->split.scale == scale &&
           memcmp(mp, &cur->mass, sizeof *mp) == 0 && memcmp(ma, cur->ma, sizeof cur->ma) == 0;
}

/* Eigenvalues (ascending) of L^-1 M_res L^-T, L L^T = M_E = diag(m_E 1, I_E); they are mu - 1,
 * mu the eigenvalues of M_E^-1 (M_RB,G + M_A,G). Returns 0 if M_E is not positive definite. */
static int residual_eigenvalues(const ssAddedMassSplit *s, double e[6])
{
    if (!s) return 0;
    double ie[9], lr[9], Li[6][6] = {{0}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) ie[i * 3 + j] = s->engine_inertia[i][j];
    if (!(s->engine_mass > 0.0) || !cholesky(3, ie, lr, 0.0, NULL, NULL)) return 0;
    for (int i = 0; i < 3; i++) Li[i][i] = 1.0 / sqrt(s->engine_mass);
    /* inverse of the lower-triangular lr by forward substitution, column by column */
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < 3; i++) {
            double v = (i == c) ? 1.0 : 0.0;
            for (int k = 0; k < i; k++) v -= lr[i * 3 + k] * Li[3 + k][3 + c];
            Li[3 + i][3 + c] = v / lr[i * 3 + i];
        }
    double T[6][6], K[36];
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double v = 0.0;
            for (int k = 0; k < 6; k++) v += Li[i][k] * s->m_res[k][j];
            T[i][j] = v;
        }
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double v = 0.0;
            for (int k = 0; k < 6; k++) v += T[i][k] * Li[j][k];
            K[i * 6 + j] = v;
        }
    ss_sym_eigenvalues(6, K, e);
    return 1;
}

double ss_added_mass_spectral_radius(const ssAddedMassSplit *s)
{
    double e[6];
    if (!residual_eigenvalues(s, e)) return (double)INFINITY;
    return fmax(fabs(e[0]), fabs(e[5]));
}

double ss_added_mass_balance_scale(const ssAddedMassSplit *s, double *rho_balanced)
{
    double e[6];
    if (!residual_eigenvalues(s, e) || !(1.0 + e[0] > 0.0)) {
        if (rho_balanced) *rho_balanced = (double)INFINITY;
        return 1.0;
    }
    const double mu_min = 1.0 + e[0], mu_max = 1.0 + e[5];
    if (rho_balanced) *rho_balanced = (mu_max - mu_min) / (mu_max + mu_min);
    return s->scale * 0.5 * (mu_min + mu_max);
}

/* ---- the engine wrench --------------------------------------------------------------------- */

void ss_adapter_engine_wrench(const ssLoads *L, const ssAddedMassSplit *s, const double nu[6],
                              const double nudot[6], double force[3], double torque[3])
{
    if (!L || !s || !nu || !nudot || !force || !torque) return;
    const double *r = s->com, *w = nu + 3, *wd = nudot + 3;
    double vg[3], vgd[3], t[3], res[6], nug[6];
    /* velocity and acceleration of G: v_G = v_O + w x r, v_G' = v_O' + w' x r (r fixed) */
    ss_v3_cross(w, r, t);
    for (int i = 0; i < 3; i++) vg[i] = nu[i] + t[i];
    ss_v3_cross(wd, r, t);
    for (int i = 0; i < 3; i++) {
        vgd[i] = nudot[i] + t[i];
        nug[i] = vgd[i];
        nug[3 + i] = wd[i];
    }
    for (int i = 0; i < 6; i++) {
        double v = 0.0;
        for (int j = 0; j < 6; j++) v += s->m_res[i][j] * nug[j];
        res[i] = v;
    }
    const double *F = L->tau_ext, *M = L->tau_ext + 3;
    double rxF[3], wxv[3], aw[3], wxaw[3];
    /* the engine's own Coriolis of the inflated part: (m_E - m) w x v_G, w x (I_E - I_G) w */
    double dI[3][3], dm = s->engine_mass - s->rigid.mass;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) dI[i][j] = s->engine_inertia[i][j] - s->rigid.inertia[i][j];
    if (s->scale == 1.0) { /* exactly alpha and A_rot */
        dm = s->alpha;
        memcpy(dI, s->a_rot, sizeof dI);
    }
    ss_v3_cross(r, F, rxF);
    ss_v3_cross(w, vg, wxv);
    ss_m3_mulv(SS_CM3(dI), w, aw);
    ss_v3_cross(w, aw, wxaw);
    for (int i = 0; i < 3; i++) {
        force[i] = F[i] - res[i] + dm * wxv[i];
        torque[i] = M[i] - rxF[i] - res[3 + i] + wxaw[i];
    }
}

void ss_adapter_nu_dot(const double R[3][3], const double nu[6], const double v_prev[3],
                       const double w_prev[3], const double v[3], const double w[3], double dt,
                       double nudot[6])
{
    if (!R || !nu || !v_prev || !w_prev || !v || !w || !nudot) return;
    double a[3], al[3], ab[3], wxv[3];
    for (int i = 0; i < 3; i++) {
        a[i] = (v[i] - v_prev[i]) / dt;
        al[i] = (w[i] - w_prev[i]) / dt;
    }
    ss_m3_tmulv(R, a, ab);
    ss_v3_cross(nu + 3, nu, wxv);
    for (int i = 0; i < 3; i++) nudot[i] = ab[i] - wxv[i];
    ss_m3_tmulv(R, al, nudot + 3);
}

/* ---- one engine step ----------------------------------------------------------------------- */

ssStatus ss_adapter_step_wrench(const ssFrameMap *map, const ssLoads *L, const ssAddedMassSplit *s,
                                const double x[13], const double *nudot_predicted, double dt,
                                double t, ssAdapterHistory *h, double nudot[6], double force_w[3],
                                double torque_w[3], ssError *err)
{
    if (!map || !L || !s || !x || !h || !force_w || !torque_w)
        return ss_error_set(err, SS_ERR_INVALID, "loads", "%s", "NULL argument");
    double R[3][3], v_ned[3], w_ned[3], nd[6];
    ss_quat_to_matrix(x + 3, R);
    for (int i = 0; i < 3; i++) {
        v_ned[i] = R[i][0] * x[7] + R[i][1] * x[8] + R[i][2] * x[9];
        w_ned[i] = R[i][0] * x[10] + R[i][1] * x[11] + R[i][2] * x[12];
    }
    if (nudot_predicted)
        memcpy(nd, nudot_predicted, sizeof nd);
    else if (h->have_prev)
        ss_adapter_nu_dot(SS_CM3(R), x + 7, h->v_prev, h->w_prev, v_ned, w_ned, h->dt_prev, nd);
    else
        memset(nd, 0, sizeof nd);
    double f_frd[3], t_frd[3], f_ned[3], t_ned[3];
    ss_adapter_engine_wrench(L, s, x + 7, nd, f_frd, t_frd);
    ss_m3_mulv(SS_CM3(R), f_frd, f_ned);
    ss_m3_mulv(SS_CM3(R), t_frd, t_ned);
    ss_frame_vec_from_ned(map, f_ned, force_w);
    ss_frame_vec_from_ned(map, t_ned, torque_w);
    for (int i = 0; i < 3; i++)
        if (!isfinite(force_w[i]) || !isfinite(torque_w[i]))
            return ss_error_set(err, SS_ERR_NUMERIC, "loads",
                                "the wrench for the engine is not finite (force %g %g %g N, "
                                "torque %g %g %g N m) at t = %.6f s", force_w[0], force_w[1],
                                force_w[2], torque_w[0], torque_w[1], torque_w[2], t);
    memcpy(h->v_prev, v_ned, sizeof v_ned);
    memcpy(h->w_prev, w_ned, sizeof w_ned);
    h->dt_prev = dt;
    h->have_prev = 1;
    if (nudot) memcpy(nudot, nd, sizeof nd);
    return SS_OK;
}

double ss_adapter_rho_check(const ssAddedMassSplit *s, long steps, int interval, double max_rho,
                            int balance, double scale, double *rho_max, long *exceeded)
{
    if (!s || !rho_max || interval <= 0 || steps % interval != 0) return scale;
    const double rho = ss_added_mass_spectral_radius(s);
    if (rho > *rho_max) *rho_max = rho;
    if (!(rho < max_rho) && exceeded) (*exceeded)++;
    return balance ? ss_added_mass_balance_scale(s, NULL) : scale;
}

void ss_adapter_timing_add(ssAdapterTiming *t, double whole_s, double model_s)
{
    if (!t) return;
    t->timed++;
    t->model_sum += model_s;
    double own = whole_s - model_s - 2.0 * t->clock_read;
    if (own < 0.0) own = 0.0;
    if (t->own_kept >= 8 && own > 20.0 * t->own_sum / (double)t->own_kept) {
        t->own_dropped++;
        return;
    }
    t->own_kept++;
    t->own_sum += own;
}

void ss_adapter_timing_estimate(const ssAdapterTiming *t, long steps, double *adapter_s,
                                double *model_s)
{
    if (!adapter_s || !model_s) return;
    *adapter_s = *model_s = 0.0;
    if (!t || t->timed <= 0) return;
    *model_s = (double)steps * t->model_sum / (double)t->timed;
    const double own = t->own_kept > 0 ? (double)steps * t->own_sum / (double)t->own_kept : 0.0;
    *adapter_s = *model_s + own;
}

ssStatus ss_adapter_startup_check(const ssMassProps *mp, const double ma[6][6],
                                  ssAddedMassScheme scheme, int balance, double max_rho,
                                  double *scale, double *rho, double *rho_unbalanced,
                                  ssError *err)
{
    ssAddedMassSplit sp;
    if (!scale || !rho || !rho_unbalanced)
        return ss_error_set(err, SS_ERR_INVALID, "added_mass", "%s", "NULL output");
    ssStatus st = ss_added_mass_split(mp, ma, scheme, 1.0, &sp, err);
    if (st != SS_OK) return st;
    double r = ss_added_mass_spectral_radius(&sp);
    *rho_unbalanced = r;
    *scale = 1.0;
    if (balance) {
        *scale = ss_added_mass_balance_scale(&sp, NULL);
        if ((st = ss_added_mass_split(mp, ma, scheme, *scale, &sp, err)) != SS_OK) return st;
        r = ss_added_mass_spectral_radius(&sp);
    }
    *rho = r;
    if (!(r < max_rho))
        return ss_error_set(err, SS_ERR_NUMERIC, "added_mass",
                            "start-up check: the explicit added-mass residual has spectral radius "
                            "rho(M_E^-1 M_res) = %.4g >= %.4g (it would diverge; engine mass "
                            "%.4g kg, added-mass eigenvalues %.4g..%.4g kg)", r, max_rho,
                            sp.engine_mass, sp.lin_eig[0], sp.lin_eig[2]);
    return SS_OK;
}
