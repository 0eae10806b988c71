/* Floaters (subsim/floater.h): submerged volumes of the cell model against exact values for box,
 * sphere, cylinder, capsule and a mesh; the equilibrium draft of a box floe; continuity through
 * the surface; the mesh checks; the drag's sign. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ss_test.h"
#include "subsim/floater.h"

#define PI 3.14159265358979323846

static void rot_identity(double R[3][3])
{
    memset(R, 0, sizeof(double) * 9);
    R[0][0] = R[1][1] = R[2][2] = 1.0;
}

/* R = Rz(y) Ry(p) Rx(r) */
static void rot_euler(double r, double p, double y, double R[3][3])
{
    const double cr = cos(r), sr = sin(r), cp = cos(p), sp = sin(p), cy = cos(y), sy = sin(y);
    R[0][0] = cy * cp; R[0][1] = cy * sp * sr - sy * cr; R[0][2] = cy * sp * cr + sy * sr;
    R[1][0] = sy * cp; R[1][1] = sy * sp * sr + cy * cr; R[1][2] = sy * sp * cr - cy * sr;
    R[2][0] = -sp;     R[2][1] = cp * sr;                R[2][2] = cp * cr;
}

static double clamp(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

/* The 12 triangles of a box of edges L centred at c (outward, counter-clockwise). */
static void box_mesh(const double L[3], const double c[3], double v[24], int t[36])
{
    for (int i = 0; i < 8; i++)
        for (int k = 0; k < 3; k++) v[3 * i + k] = c[k] + ((i >> k) & 1 ? 0.5 : -0.5) * L[k];
    static const int T[36] = {0, 2, 1, 1, 2, 3,  4, 5, 6, 5, 7, 6,  0, 1, 4, 1, 5, 4,
                              2, 6, 3, 3, 6, 7,  0, 4, 2, 2, 4, 6,  1, 3, 5, 3, 7, 5};
    memcpy(t, T, sizeof T);
}

static void test_box(void)
{
    ssFloaterDef d = ss_default_floater_def();
    d.size[0] = 2.0; d.size[1] = 1.5; d.size[2] = 0.5;
    ssError e;
    ssFloater *f = ss_floater_create(&d, &e);
    SS_CHECK("box created", f != NULL);
    if (!f) return;
    SS_CHECK_REL("box volume", 1.5, ss_floater_volume(f), 1e-12, 0);
    double R[3][3], cb[3];
    rot_identity(R);
    double maxerr = 0.0;
    for (int i = 0; i <= 40; i++) {
        double z = -0.4 + 0.8 * i / 40.0; /* centre depth */
        double p[3] = {3.0, -1.0, z};
        double V = ss_floater_submerged(f, p, SS_CONST_M3(R), cb);
        double exact = 2.0 * 1.5 * clamp(z + 0.25, 0.0, 0.5);
        maxerr = fmax(maxerr, fabs(V - exact));
        if (exact > 0.0 && exact < 1.5)
            SS_CHECK_NEAR("box wet centroid z", 0.5 * (fmax(-z, -0.25) + 0.25), cb[2], 1e-12);
    }
    printf("box: max |V - exact| over depths = %.3g m^3 (of 1.5)\n", maxerr);
    SS_CHECK_NEAR("box submerged volume vs exact (upright)", 0.0, maxerr, 1e-12);
    /* the centroid of the wet part of an upright box: z from -(z+0.25)... body z of the
       wet part spans [-z, 0.25] (NED: deeper is +z) */
    double p[3] = {0, 0, 0.05};
    ss_floater_submerged(f, p, SS_CONST_M3(R), cb);
    SS_CHECK_NEAR("box wet centroid body z", 0.5 * (-0.05 + 0.25), cb[2], 1e-12);
    ss_floater_destroy(f);
}

static void test_sphere(void)
{
    ssFloaterDef d = ss_default_floater_def();
    d.shape = SS_FLOATER_SPHERE;
    d.radius = 0.7;
    d.grid[0] = d.grid[1] = d.grid[2] = 40;
    ssError e;
    ssFloater *f = ss_floater_create(&d, &e);
    SS_CHECK("sphere created", f != NULL);
    if (!f) return;
    const double r = 0.7, Vs = 4.0 / 3.0 * PI * r * r * r;
    SS_CHECK_REL("sphere volume", Vs, ss_floater_volume(f), 1e-12, 0);
    double R[3][3], maxrel = 0.0;
    rot_euler(0.3, -0.2, 1.1, R); /* a sphere does not care */
    for (int i = 0; i <= 28; i++) {
        double z = -r + 2.0 * r * i / 28.0;
        double p[3] = {0, 0, z};
        double h = clamp(z + r, 0.0, 2.0 * r); /* wet cap height */
        double exact = PI * h * h * (3.0 * r - h) / 3.0;
        double V = ss_floater_submerged(f, p, SS_CONST_M3(R), NULL);
        maxrel = fmax(maxrel, fabs(V - exact) / Vs);
    }
    printf("sphere (grid 40^3): max |V - exact| / V_sphere = %.3g\n", maxrel);
    SS_CHECK_NEAR("sphere submerged volume vs cap formula (rel. to the sphere)", 0.0, maxrel, 0.01);
    ss_floater_destroy(f);
}

static void test_cylinder_capsule(void)
{
    ssFloaterDef d = ss_default_floater_def();
    d.shape = SS_FLOATER_CYLINDER;
    d.radius = 0.4;
    d.length = 1.2;
    d.axis = 0; /* horizontal: circular segments */
    d.grid[0] = d.grid[1] = d.grid[2] = 40;
    ssError e;
    ssFloater *f = ss_floater_create(&d, &e);
    SS_CHECK("cylinder created", f != NULL);
    if (!f) return;
    const double r = 0.4, L = 1.2, Vc = PI * r * r * L;
    double R[3][3], maxrel = 0.0;
    rot_identity(R);
    for (int i = 0; i <= 20; i++) {
        double z = -r + 2.0 * r * i / 20.0;
        double p[3] = {0, 0, z};
        double h = clamp(z + r, 0.0, 2.0 * r);
        double seg = r * r * acos((r - h) / r) - (r - h) * sqrt(fmax(0.0, 2.0 * r * h - h * h));
        double V = ss_floater_submerged(f, p, SS_CONST_M3(R), NULL);
        maxrel = fmax(maxrel, fabs(V - seg * L) / Vc);
    }
    printf("horizontal cylinder (grid 40^3): max |V - exact| / V = %.3g\n", maxrel);
    SS_CHECK_NEAR("horizontal cylinder submerged volume vs segment formula", 0.0, maxrel, 0.01);
    ss_floater_destroy(f);

    d.shape = SS_FLOATER_CAPSULE;
    d.axis = 2; /* vertical capsule: a cap, the cylinder, a cap */
    f = ss_floater_create(&d, &e);
    SS_CHECK("capsule created", f != NULL);
    if (!f) return;
    const double Vk = PI * r * r * (L + 4.0 / 3.0 * r);
    SS_CHECK_REL("capsule volume", Vk, ss_floater_volume(f), 1e-12, 0);
    maxrel = 0.0;
    const double H = L + 2.0 * r;
    for (int i = 0; i <= 30; i++) {
        double z = -0.5 * H + H * i / 30.0;
        double p[3] = {0, 0, z};
        double w = clamp(z + 0.5 * H, 0.0, H); /* wet height from the bottom */
        double hb = fmin(w, r), exact = PI * hb * hb * (3.0 * r - hb) / 3.0;
        if (w > r) exact += PI * r * r * fmin(w - r, L);
        if (w > r + L) { /* everything but the dry top cap of height H - w */
            double dry = H - w;
            exact = Vk - PI * dry * dry * (3.0 * r - dry) / 3.0;
        }
        double V = ss_floater_submerged(f, p, SS_CONST_M3(R), NULL);
        maxrel = fmax(maxrel, fabs(V - exact) / Vk);
    }
    printf("vertical capsule (grid 40^3): max |V - exact| / V = %.3g\n", maxrel);
    SS_CHECK_NEAR("capsule submerged volume vs exact", 0.0, maxrel, 0.01);
    ss_floater_destroy(f);
}

static void test_mesh(void)
{
    const double L[3] = {1.0, 0.6, 0.4}, c[3] = {0.2, -0.1, 0.05};
    double v[24];
    int t[36];
    box_mesh(L, c, v, t);
    ssFloaterDef dm = ss_default_floater_def();
    dm.shape = SS_FLOATER_MESH;
    dm.vertices = v;
    dm.n_vertices = 8;
    dm.triangles = t;
    dm.n_triangles = 12;
    dm.grid[0] = dm.grid[1] = dm.grid[2] = 24;
    ssError e;
    ssFloater *fm = ss_floater_create(&dm, &e);
    SS_CHECK("box mesh created", fm != NULL);
    ssFloaterDef db = ss_default_floater_def();
    for (int k = 0; k < 3; k++) {
        db.size[k] = L[k];
        db.position[k] = c[k];
    }
    db.grid[0] = db.grid[1] = db.grid[2] = 24;
    ssFloater *fb = ss_floater_create(&db, &e);
    if (!fm || !fb) {
        fprintf(stderr, "mesh: %s\n", e.message);
        ss_floater_destroy(fm);
        ss_floater_destroy(fb);
        return;
    }
    SS_CHECK_REL("mesh volume (divergence theorem)", 0.24, ss_floater_volume(fm), 1e-12, 0);
    double maxd = 0.0;
    for (int i = 0; i < 30; i++) {
        double R[3][3];
        rot_euler(0.37 * i, 0.21 * i - 1.0, 0.13 * i, R);
        double p[3] = {1.0, 2.0, -0.3 + 0.02 * i}, cm[3], cbx[3];
        double Vm = ss_floater_submerged(fm, p, SS_CONST_M3(R), cm), Vb = ss_floater_submerged(fb, p, SS_CONST_M3(R), cbx);
        maxd = fmax(maxd, fabs(Vm - Vb) / 0.24);
    }
    printf("box mesh vs box shape, 30 attitudes: max |dV| / V = %.3g\n", maxd);
    SS_CHECK_NEAR("mesh of a box = box shape (same cells)", 0.0, maxd, 1e-9);
    ss_floater_destroy(fm);
    ss_floater_destroy(fb);

    /* a clockwise mesh is accepted (flipped); an open or broken one is refused */
    int tf[36];
    for (int k = 0; k < 12; k++) {
        tf[3 * k] = t[3 * k];
        tf[3 * k + 1] = t[3 * k + 2];
        tf[3 * k + 2] = t[3 * k + 1];
    }
    dm.triangles = tf;
    fm = ss_floater_create(&dm, &e);
    SS_CHECK("clockwise mesh accepted", fm != NULL);
    if (fm) SS_CHECK_REL("clockwise mesh volume", 0.24, ss_floater_volume(fm), 1e-12, 0);
    ss_floater_destroy(fm);
    dm.triangles = t;
    dm.n_triangles = 11;
    fm = ss_floater_create(&dm, &e);
    SS_CHECK("open mesh refused", fm == NULL && e.status == SS_ERR_INVALID &&
                                      strstr(e.message, "not closed") != NULL);
    printf("open mesh: %s\n", e.message);
    dm.n_triangles = 12;
    int tb[36];
    memcpy(tb, t, sizeof tb);
    tb[5] = 9;
    dm.triangles = tb;
    fm = ss_floater_create(&dm, &e);
    SS_CHECK("bad index refused", fm == NULL && !strcmp(e.field, "floater.triangles"));
    printf("bad index: %s\n", e.message);
}

/* Box floe of ice: the draft where buoyancy = weight, by bisection on the cell model, and by a
 * damped heave integration with ss_floater_loads. Analytic: draft = rho_ice / rho_w h. */
static void test_floe_draft(void)
{
    const double rho_i = 917.0, rho_w = 1025.0, h = 0.6;
    ssFloaterDef d = ss_default_floater_def();
    d.size[0] = 3.0; d.size[1] = 2.0; d.size[2] = h;
    ssError e;
    ssFloater *f = ss_floater_create(&d, &e);
    if (!f) { SS_CHECK("floe created", 0); return; }
    const double m = rho_i * 3.0 * 2.0 * h, W = m * d.gravity;
    double R[3][3];
    rot_identity(R);
    double lo = -h, hi = h;
    for (int it = 0; it < 100; it++) {
        double z = 0.5 * (lo + hi), p[3] = {0, 0, z};
        double B = rho_w * d.gravity * ss_floater_submerged(f, p, SS_CONST_M3(R), NULL);
        if (B > W) hi = z; else lo = z;
    }
    const double zc = 0.5 * (lo + hi), draft = zc + 0.5 * h, exact = rho_i / rho_w * h;
    printf("floe: equilibrium draft %.9f m, analytic %.9f m, rel. error %.3g\n", draft, exact,
           fabs(draft - exact) / exact);
    SS_CHECK_REL("floe static draft = rho_i/rho_w h (1 %)", exact, draft, 0.01, 0);
    /* dynamic: drop it from 10 cm above the equilibrium, semi-implicit Euler, dt 1 ms */
    ssFloaterPose ps;
    memset(&ps, 0, sizeof ps);
    rot_identity(ps.R);
    ps.position[2] = -0.5 * h + exact - 0.1;
    for (int i = 0; i < 60000; i++) {
        ssFloaterLoads Lo;
        ss_floater_loads(f, &ps, &Lo, NULL);
        ps.velocity[2] += 1e-3 * (Lo.force[2] + W) / m;
        ps.position[2] += 1e-3 * ps.velocity[2];
    }
    const double draft_dyn = ps.position[2] + 0.5 * h;
    printf("floe: dynamic draft after 60 s %.9f m (rel. error %.3g), speed %.3g m/s\n", draft_dyn,
           fabs(draft_dyn - exact) / exact, fabs(ps.velocity[2]));
    SS_CHECK_REL("floe settles at the analytic draft (1 %)", exact, draft_dyn, 0.01, 0);
    SS_CHECK_NEAR("floe at rest", 0.0, ps.velocity[2], 1e-3);
    ss_floater_destroy(f);
}

/* Debris sinks: a 2500 kg/m^3 box (concrete) released half submerged goes under and falls at a
 * steady speed where its drag carries its net weight. */
static void test_debris_sinks(void)
{
    const double rho_b = 2500.0, L[3] = {0.4, 0.3, 0.2}, V = L[0] * L[1] * L[2];
    ssFloaterDef d = ss_default_floater_def();
    for (int k = 0; k < 3; k++) d.size[k] = L[k];
    ssError e;
    ssFloater *f = ss_floater_create(&d, &e);
    if (!f) { SS_CHECK("debris created", 0); return; }
    const double m = rho_b * V, W = m * d.gravity;
    ssFloaterPose ps;
    memset(&ps, 0, sizeof ps);
    rot_identity(ps.R);
    ps.position[2] = 0.0; /* centre at the surface: half submerged */
    double a_last = 0.0, frac = 0.0, net = 0.0;
    for (int i = 0; i < 20000; i++) { /* 20 s, dt 1 ms, semi-implicit Euler */
        ssFloaterLoads Lo;
        ss_floater_loads(f, &ps, &Lo, NULL);
        const double a = (Lo.force[2] + W) / m;
        if (i == 19999) {
            a_last = a;
            frac = Lo.fraction;
            net = W - (-Lo.buoyancy[2]);
        }
        ps.velocity[2] += 1e-3 * a;
        ps.position[2] += 1e-3 * ps.velocity[2];
    }
    printf("debris (2500 kg/m^3 box): after 20 s at depth %.2f m, sinking at %.3f m/s (acceleration %.2e m/s^2), "
           "submerged fraction %.3f, net weight %.1f N\n", ps.position[2], ps.velocity[2], a_last, frac, net);
    SS_CHECK("debris sinks (deeper than 2 m after 20 s)", ps.position[2] > 2.0);
    SS_CHECK_NEAR("debris fully submerged", 1.0, frac, 1e-12);
    SS_CHECK_REL("debris net weight = (rho_b - rho_w) g V", (rho_b - d.water_density) * d.gravity * V, net, 1e-9, 0);
    SS_CHECK("debris at a steady sinking speed (|a| < 1e-3 m/s^2)", fabs(a_last) < 1e-3 && ps.velocity[2] > 0.0);
    ss_floater_destroy(f);
}

static void test_continuity_and_loads(void)
{
    ssFloaterDef d = ss_default_floater_def();
    d.shape = SS_FLOATER_SPHERE;
    d.radius = 0.5;
    ssError e;
    ssFloater *f = ss_floater_create(&d, &e);
    if (!f) { SS_CHECK("sphere created", 0); return; }
    double R[3][3];
    rot_euler(0.2, 0.4, 0.1, R);
    /* volume through the surface in 1e-5 m steps: no jump bigger than the slope allows
       (pi r^2 dz) */
    double prev = -1.0, maxjump = 0.0;
    for (int i = 0; i <= 20000; i++) {
        double p[3] = {0, 0, -0.6 + 1.2 * i / 20000.0};
        double V = ss_floater_submerged(f, p, SS_CONST_M3(R), NULL);
        if (prev >= 0.0) maxjump = fmax(maxjump, fabs(V - prev));
        prev = V;
    }
    printf("sphere: largest volume change per 6e-5 m step through the surface %.3g m^3 "
           "(pi r^2 dz = %.3g)\n", maxjump, PI * 0.25 * 6e-5);
    SS_CHECK("continuous through the surface", maxjump <= 2.0 * PI * 0.25 * 6e-5);
    /* drag opposes the motion; buoyancy up; no load when dry */
    ssFloaterPose ps;
    memset(&ps, 0, sizeof ps);
    memcpy(ps.R, R, sizeof R);
    ps.position[2] = 2.0;
    ps.velocity[0] = 1.5;
    ps.omega[2] = 0.7;
    ssFloaterLoads Lo;
    SS_CHECK("loads ok", ss_floater_loads(f, &ps, &Lo, &e) == SS_OK);
    SS_CHECK_NEAR("fully submerged fraction", 1.0, Lo.fraction, 1e-12);
    SS_CHECK_REL("buoyancy rho g V", -1025.0 * 9.81 * ss_floater_volume(f), Lo.buoyancy[2], 1e-12, 0);
    SS_CHECK("drag opposes the velocity", Lo.drag[0] < 0.0);
    SS_CHECK("angular damping opposes omega", Lo.drag_moment[2] < 0.0);
    ps.position[2] = -2.0;
    ss_floater_loads(f, &ps, &Lo, &e);
    SS_CHECK_NEAR("dry: no force", 0.0, fabs(Lo.force[0]) + fabs(Lo.force[1]) + fabs(Lo.force[2]), 0.0);
    ps.position[0] = NAN;
    SS_CHECK("non-finite pose refused", ss_floater_loads(f, &ps, &Lo, &e) == SS_ERR_INVALID);
    ss_floater_destroy(f);
    /* a tilted half-submerged box rights itself: the moment about its centre opposes the roll */
    ssFloaterDef b = ss_default_floater_def();
    b.size[0] = 2.0; b.size[1] = 1.0; b.size[2] = 0.4;
    f = ss_floater_create(&b, &e);
    if (!f) return;
    memset(&ps, 0, sizeof ps);
    rot_euler(0.1, 0.0, 0.0, ps.R);
    SS_CHECK("loads ok", ss_floater_loads(f, &ps, &Lo, &e) == SS_OK);
    SS_CHECK("righting moment opposes a positive roll", Lo.moment[0] < 0.0);
    ss_floater_destroy(f);
    /* invalid definitions name the field */
    b.size[1] = -1.0;
    f = ss_floater_create(&b, &e);
    SS_CHECK("negative size refused", f == NULL && !strcmp(e.field, "floater.size[1]"));
}

int main(void)
{
    test_box();
    test_sphere();
    test_cylinder_capsule();
    test_mesh();
    test_floe_draft();
    test_debris_sinks();
    test_continuity_and_loads();
    return ss_test_finish("floater");
}
