/* The viewer (issue 14): scene.json, view.html, subsim view / export, the glTF binary against the
 * glTF 2.0 rules, the npm glTF validator when it can be installed, and the page in a real
 * browser (headless Chromium).
 *   test_viewer MODE SUBSIM SRC     MODE: files | gltf | validator | browser
 * Exit 77 (CTest SKIP_RETURN_CODE) only where the tool cannot be had: no browser, no npm or no
 * network for the validator. */
#define _POSIX_C_SOURCE 200809L
#include <jansson.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "ss_test.h"
#include "ss_test_proc.h"

#define SKIP 77
#define PI 3.14159265358979323846

static const char *bin, *src;
static char tmp[512];

/* Runs a shell command (our own paths only), output into out (may be NULL); the exit code. */
static int sh(const char *cmd, char *out, size_t cap)
{
    FILE *p = popen(cmd, "r");
    if (!p) return -1;
    size_t n = 0;
    char junk[4096];
    for (;;) {
        size_t k = out ? fread(out + n, 1, cap - 1 - n, p) : fread(junk, 1, sizeof junk, p);
        if (k == 0) break;
        if (out) n += k;
        if (out && n >= cap - 1) break;
    }
    if (out) out[n] = '\0';
    int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int subsim(const char *args, char *out, size_t cap)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "'%s' %s 2>&1", bin, args);
    return sh(cmd, out, cap);
}

static unsigned char *slurp(const char *path, size_t *n)
{
    *n = 0;
    return (unsigned char *)ss_test_slurp(path, n);
}

/* trajectory.csv columns t_s, x_m, y_m, z_m, roll_deg, pitch_deg, yaw_deg */
typedef struct Traj {
    long n;
    double (*r)[7];
} Traj;

static int traj_load(const char *path, Traj *t)
{
    t->r = (double(*)[7])ss_test_csv_numbers(path, 7, &t->n);
    return t->n > 1 ? 0 : -1;
}

/* Linear interpolation of column k at time T (the page's rule; yaw stays far from +-180 here). */
static double traj_at(const Traj *t, double T, int k)
{
    for (long i = 0; i + 1 < t->n; i++)
        if (t->r[i + 1][0] >= T) {
            double f = (T - t->r[i][0]) / (t->r[i + 1][0] - t->r[i][0]);
            return t->r[i][k] + f * (t->r[i + 1][k] - t->r[i][k]);
        }
    return t->r[t->n - 1][k];
}

/* tanks.csv: per row t_s, tank, mass_kg, level_m (columns 0, 1, 3, 14) */
typedef struct Tanks {
    long n;
    double (*r)[4];
} Tanks;

static int tanks_load(const char *path, Tanks *t)
{
    double *v = ss_test_csv_numbers(path, 15, &t->n);
    t->r = t->n > 0 ? malloc(sizeof(double[4]) * (size_t)t->n) : NULL;
    for (long i = 0; t->r && i < t->n; i++) {
        const double *row = v + 15 * i;
        t->r[i][0] = row[0];
        t->r[i][1] = row[1];
        t->r[i][2] = row[3];
        t->r[i][3] = row[14];
    }
    free(v);
    return t->r && t->n > 1 ? 0 : -1;
}

/* Column k (2 mass, 3 level) of tank j at time T, linear. */
static double tank_at(const Tanks *t, int j, double T, int k)
{
    long prev = -1;
    for (long i = 0; i < t->n; i++) {
        if ((int)t->r[i][1] != j) continue;
        if (t->r[i][0] >= T && prev >= 0) {
            double f = (T - t->r[prev][0]) / (t->r[i][0] - t->r[prev][0]);
            return t->r[prev][k] + f * (t->r[i][k] - t->r[prev][k]);
        }
        prev = i;
    }
    return prev >= 0 ? t->r[prev][k] : (double)NAN;
}

/* A short run of the main case into tmp/run (ref: no engine needed). */
static int short_run(double duration)
{
    char args[2048], out[8192];
    snprintf(args, sizeof args, "run '%s/scenarios/bb2_emergency_rise.yaml' --duration %g --no-plots --quiet --out '%s/run'",
             src, duration, tmp);
    int rc = subsim(args, out, sizeof out);
    if (rc != 0) fprintf(stderr, "subsim %s: exit %d\n%s\n", args, rc, out);
    SS_CHECK_EQ_INT("short run exit code", 0, rc);
    return rc;
}

/* ---------------------------------------------------------------------------------------- */
/* files: scene.json against the scenario, view.html self-contained, the CLI's errors          */

static void test_files(void)
{
    if (short_run(0.5) != 0) return;
    char p[1024];
    snprintf(p, sizeof p, "%s/run/scene.json", tmp);
    json_error_t je;
    json_t *s = json_load_file(p, 0, &je);
    SS_CHECK("scene.json parses", s != NULL);
    if (!s) return;
    /* the hull profile: r(0) = D/2 in the parallel middle body, 0 at both tips; tank capacity
       = rho pi r^2 L of the scenario's cylinders (32.65 kg) */
    json_t *st = json_object_get(json_object_get(s, "hull"), "stations");
    size_t ns = json_array_size(st);
    SS_CHECK("hull stations >= 40", ns >= 40);
    double rmax = 0, x0 = json_number_value(json_array_get(json_array_get(st, 0), 0));
    double xl = json_number_value(json_array_get(json_array_get(st, ns - 1), 0));
    for (size_t i = 0; i < ns; i++) rmax = fmax(rmax, json_number_value(json_array_get(json_array_get(st, i), 1)));
    SS_CHECK_NEAR("max station radius = D/2 (m)", 0.24, rmax, 1e-9);
    SS_CHECK_NEAR("tail tip x = -L/2 (m)", -1.755, x0, 1e-12);
    SS_CHECK_NEAR("nose tip x = +L/2 (m)", 1.755, xl, 1e-12);
    SS_CHECK_NEAR("tail tip radius (m)", 0.0, json_number_value(json_array_get(json_array_get(st, 0), 1)), 1e-12);
    json_t *t0 = json_array_get(json_object_get(s, "tanks"), 0);
    SS_CHECK_NEAR("tank1 capacity = rho pi r^2 L (kg)", 1025.0 * PI * 0.13 * 0.13 * 0.6,
                  json_number_value(json_object_get(t0, "capacity_kg")), 1e-7);
    SS_CHECK_NEAR("tank1 position x (m)", 0.8712, json_number_value(json_array_get(json_object_get(t0, "position_m"), 0)), 0);
    SS_CHECK("sail present", json_is_object(json_object_get(json_object_get(s, "hull"), "sail")));
    SS_CHECK_EQ_INT("four stern planes", 4, (long)json_array_size(json_object_get(json_object_get(s, "hull"), "stern_planes")));
    json_decref(s);
    /* the page: no external resource of any kind */
    snprintf(p, sizeof p, "%s/run/view.html", tmp);
    size_t n;
    unsigned char *h = slurp(p, &n);
    SS_CHECK("view.html written by subsim run", h != NULL && n > 100000);
    if (h) {
        const char *bad[] = {"<script src", "<link rel=\"stylesheet\"", "src=\"http", "href=\"http", "@import"};
        for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
            if (strstr((const char *)h, bad[i])) {
                fprintf(stderr, "FAIL: view.html has an external reference '%s'\n", bad[i]);
                ss_test_failures++;
            }
        SS_CHECK("three.js inlined (THREE.WebGLRenderer)", strstr((const char *)h, "WebGLRenderer") != NULL);
        SS_CHECK("OrbitControls inlined", strstr((const char *)h, "OrbitControls = function") != NULL);
        SS_CHECK("the data inlined", strstr((const char *)h, "\"format\":\"subsim-view\\/1\"") != NULL);
        SS_CHECK("no template marker left", strstr((const char *)h, "/*@DATA@*/") == NULL);
        free(h);
    }
    /* subsim view: several directories, errors */
    char args[2048], out[8192];
    int rc;
    snprintf(args, sizeof args, "view '%s/run' '%s/run' --out '%s/two.html'", tmp, tmp, tmp);
    SS_CHECK_EQ_INT("subsim view of two runs", 0, subsim(args, out, sizeof out));
    snprintf(p, sizeof p, "%s/two.html", tmp);
    struct stat sb;
    SS_CHECK("two-run page written", stat(p, &sb) == 0 && sb.st_size > 100000);
    snprintf(args, sizeof args, "view '%s/nothing-here'", tmp);
    rc = subsim(args, out, sizeof out);
    SS_CHECK_EQ_INT("subsim view of a missing directory: exit 2", 2, rc);
    SS_CHECK("... naming the file", strstr(out, "nothing-here") != NULL);
    SS_CHECK_EQ_INT("subsim view without a directory: exit 2", 2, subsim("view", out, sizeof out));
    SS_CHECK_EQ_INT("subsim export without --gltf: exit 2", 2, subsim("export somewhere", out, sizeof out));
    SS_CHECK_EQ_INT("subsim view --help", 0, subsim("view --help", out, sizeof out));
    SS_CHECK("view --help documents #t=", strstr(out, "#t=T") != NULL);
    SS_CHECK_EQ_INT("subsim export --help", 0, subsim("export --help", out, sizeof out));
    /* compare and run --condition all write their pages too */
    snprintf(args, sizeof args, "compare '%s/scenarios/bb2_emergency_rise.yaml' --engines ref --dt 0.1 --duration 1 --no-plots --quiet --out '%s/cmp'",
             src, tmp);
    SS_CHECK_EQ_INT("subsim compare", 0, subsim(args, out, sizeof out));
    snprintf(p, sizeof p, "%s/cmp/view.html", tmp);
    SS_CHECK("compare/view.html", stat(p, &sb) == 0 && sb.st_size > 100000);
    snprintf(p, sizeof p, "%s/cmp/scene.json", tmp);
    SS_CHECK("compare/scene.json", stat(p, &sb) == 0);
    snprintf(args, sizeof args, "run '%s/scenarios/bb2_emergency_rise.yaml' --condition all --duration 0.2 --quiet --out '%s/all'", src, tmp);
    rc = subsim(args, out, sizeof out);
    SS_CHECK_EQ_INT("subsim run --condition all", 0, rc);
    snprintf(p, sizeof p, "%s/all/ref-all/view.html", tmp);
    if (strstr(out, "plots not written")) printf("files: no gnuplot: the overlaid directory is not written, not checked\n");
    else SS_CHECK("<engine>-all/view.html (three conditions overlaid)", stat(p, &sb) == 0 && sb.st_size > 100000);
    /* a malformed trajectory: exit 2 naming the file and line */
    char big[4096];
    snprintf(big, sizeof big, "mkdir -p '%s/bad' && cp '%s/run/scene.json' '%s/bad/' && printf 't_s,z_m,roll_deg,pitch_deg,yaw_deg,u_mps\\n0,1,2,3,4,x\\n' > '%s/bad/trajectory.csv'",
             tmp, tmp, tmp, tmp);
    sh(big, NULL, 0);
    snprintf(args, sizeof args, "view '%s/bad'", tmp);
    rc = subsim(args, out, sizeof out);
    SS_CHECK_EQ_INT("malformed trajectory.csv: exit 2", 2, rc);
    SS_CHECK("... naming file:line", strstr(out, "trajectory.csv:2") != NULL);
}

/* ---------------------------------------------------------------------------------------- */
/* gltf: the binary against the glTF 2.0 rules                                                */

typedef struct Glb {
    unsigned char *b;
    size_t n;
    json_t *j;
    const unsigned char *bin;
    size_t bin_n;
} Glb;

static uint32_t u32(const unsigned char *p) { return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24; }

static int comp_size(int ct) { return ct == 5120 || ct == 5121 ? 1 : ct == 5122 || ct == 5123 ? 2 : ct == 5125 || ct == 5126 ? 4 : 0; }
static int type_n(const char *t)
{
    static const char *n[] = {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"};
    static const int c[] = {1, 2, 3, 4, 4, 9, 16};
    for (int i = 0; t && i < 7; i++)
        if (!strcmp(t, n[i])) return c[i];
    return 0;
}

/* The data of accessor a: float or uint32 values (as double), count x ncomp; NULL if bad. */
static double *acc_data(const Glb *g, int a, long *count, int *ncomp)
{
    json_t *ac = json_array_get(json_object_get(g->j, "accessors"), (size_t)a);
    json_t *bv = json_array_get(json_object_get(g->j, "bufferViews"), (size_t)json_integer_value(json_object_get(ac, "bufferView")));
    if (!ac || !bv) return NULL;
    int ct = (int)json_integer_value(json_object_get(ac, "componentType"));
    *ncomp = type_n(json_string_value(json_object_get(ac, "type")));
    *count = (long)json_integer_value(json_object_get(ac, "count"));
    size_t off = (size_t)json_integer_value(json_object_get(bv, "byteOffset")) + (size_t)json_integer_value(json_object_get(ac, "byteOffset"));
    double *d = malloc(sizeof(double) * (size_t)(*count * *ncomp) + 1);
    for (long i = 0; d && i < *count * *ncomp; i++) {
        const unsigned char *p = g->bin + off + 4 * (size_t)i;
        uint32_t v = u32(p);
        if (ct == 5126) {
            float f;
            memcpy(&f, &v, 4);
            d[i] = (double)f;
        } else d[i] = (double)v;
    }
    return d;
}

/* min/max present and equal to the data (exactly: they are the stored floats) */
static void check_bounds(const Glb *g, int a, const char *what)
{
    json_t *ac = json_array_get(json_object_get(g->j, "accessors"), (size_t)a);
    json_t *mn = json_object_get(ac, "min"), *mx = json_object_get(ac, "max");
    long n;
    int nc;
    double *d = acc_data(g, a, &n, &nc);
    char w[160];
    snprintf(w, sizeof w, "%s accessor %d has min and max of %d components", what, a, nc);
    SS_CHECK(w, d && json_array_size(mn) == (size_t)nc && json_array_size(mx) == (size_t)nc);
    for (int c = 0; d && c < nc && json_array_size(mn) == (size_t)nc; c++) {
        double lo = INFINITY, hi = -INFINITY;
        for (long i = 0; i < n; i++) {
            lo = fmin(lo, d[i * nc + c]);
            hi = fmax(hi, d[i * nc + c]);
        }
        snprintf(w, sizeof w, "%s accessor %d min[%d] = data min", what, a, c);
        SS_CHECK_NEAR(w, lo, json_number_value(json_array_get(mn, (size_t)c)), 0);
        snprintf(w, sizeof w, "%s accessor %d max[%d] = data max", what, a, c);
        SS_CHECK_NEAR(w, hi, json_number_value(json_array_get(mx, (size_t)c)), 0);
    }
    free(d);
}

static int glb_open(const char *path, Glb *g)
{
    memset(g, 0, sizeof *g);
    g->b = slurp(path, &g->n);
    SS_CHECK("the .glb exists", g->b != NULL);
    if (!g->b || g->n < 28) return -1;
    SS_CHECK_EQ_INT("magic glTF", 0x46546C67, u32(g->b));
    SS_CHECK_EQ_INT("version 2", 2, u32(g->b + 4));
    SS_CHECK_EQ_INT("header length = file size", (long)g->n, u32(g->b + 8));
    uint32_t jl = u32(g->b + 12);
    SS_CHECK_EQ_INT("chunk 0 is JSON", 0x4E4F534A, u32(g->b + 16));
    SS_CHECK_EQ_INT("JSON chunk length % 4", 0, jl % 4);
    if (20 + (size_t)jl + 8 > g->n) return -1;
    g->j = json_loadb((const char *)g->b + 20, jl, 0, NULL);
    SS_CHECK("JSON chunk parses (space padding allowed)", g->j != NULL);
    const unsigned char *c1 = g->b + 20 + jl;
    g->bin_n = u32(c1);
    g->bin = c1 + 8;
    SS_CHECK_EQ_INT("chunk 1 is BIN", 0x004E4942, u32(c1 + 4));
    SS_CHECK_EQ_INT("BIN chunk length % 4", 0, g->bin_n % 4);
    SS_CHECK_EQ_INT("BIN chunk ends the file", (long)g->n, (long)(20 + jl + 8 + g->bin_n));
    return g->j ? 0 : -1;
}

static void check_structure(const Glb *g)
{
    json_t *j = g->j;
    const char *ver = json_string_value(json_object_get(json_object_get(j, "asset"), "version"));
    SS_CHECK("asset.version 2.0", ver && !strcmp(ver, "2.0"));
    json_t *bufs = json_object_get(j, "buffers");
    SS_CHECK_EQ_INT("one buffer", 1, (long)json_array_size(bufs));
    long blen = (long)json_integer_value(json_object_get(json_array_get(bufs, 0), "byteLength"));
    SS_CHECK("buffer 0 is the BIN chunk (no uri)", json_object_get(json_array_get(bufs, 0), "uri") == NULL);
    SS_CHECK("buffer byteLength within the BIN chunk, padding < 4", blen <= (long)g->bin_n && (long)g->bin_n - blen < 4);
    json_t *views = json_object_get(j, "bufferViews");
    size_t i;
    json_t *v;
    json_array_foreach(views, i, v) {
        long off = (long)json_integer_value(json_object_get(v, "byteOffset")), len = (long)json_integer_value(json_object_get(v, "byteLength"));
        json_t *tg = json_object_get(v, "target");
        char w[96];
        snprintf(w, sizeof w, "bufferView %zu within the buffer", i);
        SS_CHECK(w, off >= 0 && len >= 1 && off + len <= blen && json_integer_value(json_object_get(v, "buffer")) == 0);
        snprintf(w, sizeof w, "bufferView %zu target", i);
        SS_CHECK(w, !tg || json_integer_value(tg) == 34962 || json_integer_value(tg) == 34963);
    }
    json_t *accs = json_object_get(j, "accessors");
    json_array_foreach(accs, i, v) {
        int ct = (int)json_integer_value(json_object_get(v, "componentType")), cs = comp_size(ct);
        int nc = type_n(json_string_value(json_object_get(v, "type")));
        long cnt = (long)json_integer_value(json_object_get(v, "count")), ao = (long)json_integer_value(json_object_get(v, "byteOffset"));
        json_t *bv = json_array_get(views, (size_t)json_integer_value(json_object_get(v, "bufferView")));
        long vo = (long)json_integer_value(json_object_get(bv, "byteOffset")), vl = (long)json_integer_value(json_object_get(bv, "byteLength"));
        char w[96];
        snprintf(w, sizeof w, "accessor %zu: component type and type valid", i);
        SS_CHECK(w, cs > 0 && nc > 0 && cnt >= 1 && bv != NULL);
        snprintf(w, sizeof w, "accessor %zu: aligned to its component size", i);
        SS_CHECK(w, cs > 0 && (vo + ao) % cs == 0);
        snprintf(w, sizeof w, "accessor %zu: within its bufferView", i);
        SS_CHECK(w, ao + cnt * nc * cs <= vl);
    }
    json_t *meshes = json_object_get(j, "meshes"), *m;
    json_array_foreach(meshes, i, m) {
        size_t k;
        json_t *pr;
        json_array_foreach(json_object_get(m, "primitives"), k, pr) {
            json_t *at = json_object_get(pr, "attributes");
            int ap = (int)json_integer_value(json_object_get(at, "POSITION"));
            SS_CHECK("primitive has POSITION", json_object_get(at, "POSITION") != NULL);
            check_bounds(g, ap, "POSITION");
            long np, ni, nn;
            int c1, c2, c3;
            double *pos = acc_data(g, ap, &np, &c1);
            double *idx = acc_data(g, (int)json_integer_value(json_object_get(pr, "indices")), &ni, &c2);
            double *nrm = acc_data(g, (int)json_integer_value(json_object_get(at, "NORMAL")), &nn, &c3);
            SS_CHECK("POSITION is VEC3, NORMAL is VEC3 of the same count", c1 == 3 && c3 == 3 && nn == np);
            SS_CHECK("triangles: indices % 3 == 0", ni % 3 == 0 && c2 == 1);
            long bad = 0, badn = 0;
            for (long q = 0; idx && q < ni; q++) bad += !(idx[q] >= 0 && idx[q] < (double)np);
            for (long q = 0; nrm && q < nn; q++)
                badn += fabs(sqrt(nrm[3 * q] * nrm[3 * q] + nrm[3 * q + 1] * nrm[3 * q + 1] + nrm[3 * q + 2] * nrm[3 * q + 2]) - 1) > 1e-4;
            SS_CHECK_EQ_INT("indices < vertex count", 0, bad);
            SS_CHECK_EQ_INT("unit normals", 0, badn);
            free(pos);
            free(idx);
            free(nrm);
        }
    }
    long nnodes = (long)json_array_size(json_object_get(j, "nodes"));
    json_array_foreach(json_object_get(j, "nodes"), i, v) {
        json_t *mi = json_object_get(v, "mesh");
        SS_CHECK("node mesh index valid", !mi || (json_integer_value(mi) >= 0 && json_integer_value(mi) < (long)json_array_size(meshes)));
    }
    json_array_foreach(json_object_get(json_array_get(json_object_get(j, "scenes"), 0), "nodes"), i, v)
        SS_CHECK("scene node index valid", json_integer_value(v) >= 0 && json_integer_value(v) < nnodes);
    /* animation samplers: input times with bounds, strictly increasing; outputs of the same
       count; rotations unit quaternions */
    json_t *an = json_array_get(json_object_get(j, "animations"), 0);
    SS_CHECK("one animation", an != NULL);
    json_t *samp = json_object_get(an, "samplers"), *ch;
    SS_CHECK("channels for translation and rotation", json_array_size(json_object_get(an, "channels")) >= 2);
    json_array_foreach(json_object_get(an, "channels"), i, ch) {
        json_t *s = json_array_get(samp, (size_t)json_integer_value(json_object_get(ch, "sampler")));
        const char *path = json_string_value(json_object_get(json_object_get(ch, "target"), "path"));
        long node = (long)json_integer_value(json_object_get(json_object_get(ch, "target"), "node"));
        SS_CHECK("channel target node valid", node >= 0 && node < nnodes && s != NULL);
        int ai = (int)json_integer_value(json_object_get(s, "input")), ao = (int)json_integer_value(json_object_get(s, "output"));
        if (i < 2) check_bounds(g, ai, "animation input");
        long ni, no;
        int ci, co;
        double *in = acc_data(g, ai, &ni, &ci), *outv = acc_data(g, ao, &no, &co);
        long nonincr = 0, badq = 0;
        for (long q = 1; in && q < ni; q++) nonincr += !(in[q] > in[q - 1]);
        SS_CHECK_EQ_INT("sampler input strictly increasing", 0, nonincr);
        SS_CHECK_EQ_INT("sampler output count = input count", ni, no);
        if (path && !strcmp(path, "rotation")) {
            SS_CHECK_EQ_INT("rotation output VEC4", 4, co);
            for (long q = 0; outv && q < no; q++) {
                const double *x = outv + 4 * q;
                badq += fabs(sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]) - 1) > 1e-6;
            }
            SS_CHECK_EQ_INT("rotations normalised", 0, badq);
        } else SS_CHECK_EQ_INT("translation output VEC3", 3, co);
        free(in);
        free(outv);
    }
}

/* The frame mapping, independently: the boat's keys against trajectory.csv. glTF is y-up with
 * X = north, Y = up, Z = east; the bow direction of the FRD body, R (1,0,0) = (cos psi cos theta,
 * sin psi cos theta, -sin theta) in NED, is (cos psi cos theta, sin theta, sin psi cos theta). */
static void check_boat_track(const Glb *g, const Traj *tr)
{
    json_t *an = json_array_get(json_object_get(g->j, "animations"), 0), *samp = json_object_get(an, "samplers");
    int at = -1, aq = -1, ai = -1;
    size_t i;
    json_t *ch;
    json_array_foreach(json_object_get(an, "channels"), i, ch) {
        if (json_integer_value(json_object_get(json_object_get(ch, "target"), "node")) != 0) continue;
        json_t *s = json_array_get(samp, (size_t)json_integer_value(json_object_get(ch, "sampler")));
        const char *path = json_string_value(json_object_get(json_object_get(ch, "target"), "path"));
        ai = (int)json_integer_value(json_object_get(s, "input"));
        if (path && !strcmp(path, "translation")) at = (int)json_integer_value(json_object_get(s, "output"));
        if (path && !strcmp(path, "rotation")) aq = (int)json_integer_value(json_object_get(s, "output"));
    }
    SS_CHECK("node 0 (the boat) animated", at >= 0 && aq >= 0);
    if (at < 0 || aq < 0) return;
    long n, nq, ni;
    int c, cq, ci;
    double *T = acc_data(g, at, &n, &c), *Q = acc_data(g, aq, &nq, &cq), *tin = acc_data(g, ai, &ni, &ci);
    SS_CHECK_EQ_INT("one key per trajectory row", tr->n, n);
    long rows[3] = {0, n / 2, n - 1};
    for (int k = 0; k < 3 && n == tr->n; k++) {
        const long r = rows[k];
        const double *row = tr->r[r];
        const double th = row[5] * PI / 180, ps = row[6] * PI / 180;
        SS_CHECK_NEAR("key time = t - t0 (s)", row[0] - tr->r[0][0], tin[r], 1e-5 * (1 + row[0]));
        SS_CHECK_NEAR("X = north (m)", row[1], T[3 * r], 1e-5 * (1 + fabs(row[1])));
        SS_CHECK_NEAR("Y = -depth (m)", -row[3], T[3 * r + 1], 1e-5 * (1 + fabs(row[3])));
        SS_CHECK_NEAR("Z = east (m)", row[2], T[3 * r + 2], 1e-5 * (1 + fabs(row[2])));
        /* rotate (1, 0, 0) by the key's quaternion (x, y, z, w) */
        const double *q = Q + 4 * r, x = q[0], y = q[1], z = q[2], w = q[3];
        const double bx = 1 - 2 * (y * y + z * z), by = 2 * (x * y + w * z), bz = 2 * (x * z - w * y);
        SS_CHECK_NEAR("bow X = cos psi cos theta", cos(ps) * cos(th), bx, 1e-5);
        SS_CHECK_NEAR("bow Y = sin theta (pitch up: bow up)", sin(th), by, 1e-5);
        SS_CHECK_NEAR("bow Z = sin psi cos theta", sin(ps) * cos(th), bz, 1e-5);
    }
    free(T);
    free(Q);
    free(tin);
}

static void test_gltf(void)
{
    if (short_run(2.0) != 0) return;
    char args[2048], out[8192], p[1024];
    snprintf(args, sizeof args, "export '%s/run' --gltf '%s/run.glb'", tmp, tmp);
    SS_CHECK_EQ_INT("subsim export exit code", 0, subsim(args, out, sizeof out));
    snprintf(p, sizeof p, "%s/run.glb", tmp);
    Glb g;
    if (glb_open(p, &g) == 0) {
        check_structure(&g);
        Traj tr;
        snprintf(p, sizeof p, "%s/run/trajectory.csv", tmp);
        if (traj_load(p, &tr) == 0) check_boat_track(&g, &tr);
        free(tr.r);
        printf("gltf: %zu bytes, %zu nodes, %zu accessors\n", g.n, json_array_size(json_object_get(g.j, "nodes")),
               json_array_size(json_object_get(g.j, "accessors")));
    }
    json_decref(g.j);
    free(g.b);
    /* a scene with bodies (ODE, when built in): the floes animated too */
    snprintf(args, sizeof args, "run '%s/scenarios/tethered_buoy.yaml' --engine ode --duration 1 --no-plots --quiet --out '%s/buoy'", src, tmp);
    int rc = subsim(args, out, sizeof out);
    if (rc == 2 && strstr(out, "not available")) {
        printf("gltf: ODE not built in: the scene-body export is not checked\n");
        return;
    }
    SS_CHECK_EQ_INT("tethered buoy run", 0, rc);
    snprintf(args, sizeof args, "export '%s/buoy' --gltf '%s/buoy.glb'", tmp, tmp);
    SS_CHECK_EQ_INT("subsim export of the buoy run", 0, subsim(args, out, sizeof out));
    snprintf(p, sizeof p, "%s/buoy.glb", tmp);
    if (glb_open(p, &g) == 0) {
        check_structure(&g);
        SS_CHECK_EQ_INT("boat + buoy animated: 4 channels", 4, (long)json_array_size(json_object_get(json_array_get(json_object_get(g.j, "animations"), 0), "channels")));
    }
    json_decref(g.j);
    free(g.b);
}

/* ---------------------------------------------------------------------------------------- */
/* validator: the Khronos glTF validator (npm gltf-validator), when npm can install it          */

static int test_validator(void)
{
    char cmd[4096], out[65536];
    if (sh("command -v npm >/dev/null 2>&1 && command -v node >/dev/null 2>&1", NULL, 0) != 0) {
        printf("SKIP: npm/node not installed: the Khronos glTF validator (npm gltf-validator) not run\n");
        return SKIP;
    }
    snprintf(cmd, sizeof cmd, "cd '%s' && timeout 180 npm install --no-audit --no-fund --no-save --fetch-retries=1 "
             "--fetch-timeout=30000 --prefix '%s/npm' gltf-validator 2>&1", tmp, tmp);
    if (sh(cmd, out, sizeof out) != 0) {
        printf("SKIP: npm could not install gltf-validator (no network?):\n%.2000s\n", out);
        return SKIP;
    }
    if (short_run(1.0) != 0) return 1;
    snprintf(cmd, sizeof cmd, "export '%s/run' --gltf '%s/run.glb'", tmp, tmp);
    SS_CHECK_EQ_INT("subsim export", 0, subsim(cmd, out, sizeof out));
    char js[1024];
    snprintf(js, sizeof js, "%s/validate.js", tmp);
    FILE *f = fopen(js, "w");
    if (!f) return 1;
    fputs("const v = require('gltf-validator'); const fs = require('fs');\n"
          "v.validateBytes(new Uint8Array(fs.readFileSync(process.argv[2]))).then(r => {\n"
          "  console.log(JSON.stringify({errors: r.issues.numErrors, warnings: r.issues.numWarnings,\n"
          "    infos: r.issues.numInfos, messages: r.issues.messages.slice(0, 30)}));\n"
          "  process.exit(r.issues.numErrors || r.issues.numWarnings ? 1 : 0);\n"
          "}).catch(e => { console.error(String(e)); process.exit(2); });\n", f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "NODE_PATH='%s/npm/node_modules' node '%s' '%s/run.glb' 2>&1", tmp, js, tmp);
    int rc = sh(cmd, out, sizeof out);
    printf("gltf-validator: %s\n", out);
    SS_CHECK_EQ_INT("glTF validator: no error, no warning", 0, rc);
    return 0;
}

/* ---------------------------------------------------------------------------------------- */
/* browser: headless Chromium on the page of a short run                                       */

static const char *find_browser(void)
{
    static char b[512];
    const char *env = getenv("SUBSIM_CHROMIUM");
    if (env && *env) return env;
    const char *c[] = {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"};
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++)
        if (access(c[i], X_OK) == 0) {
            snprintf(b, sizeof b, "%s", c[i]);
            return b;
        }
    return NULL;
}

/* The text of <pre id="ID"> in the dumped DOM, as JSON. */
static json_t *dom_json(const char *dom, const char *id)
{
    char open[96];
    snprintf(open, sizeof open, "<pre id=\"%s\">", id);
    const char *p = strstr(dom, open);
    if (!p) return NULL;
    p += strlen(open);
    const char *e = strstr(p, "</pre>");
    return e ? json_loadb(p, (size_t)(e - p), 0, NULL) : NULL;
}

typedef struct Shot {
    json_t *state, *pix;
    char png[1024];
    int console_lines;
    char error[512];
} Shot;

static int shot(const char *browser, double T, int k, Shot *s)
{
    char cmd[6000], prof[600], dom[700], log[700];
    memset(s, 0, sizeof *s);
    snprintf(prof, sizeof prof, "%s/profile%d", tmp, k);
    snprintf(dom, sizeof dom, "%s/dom%d.html", tmp, k);
    snprintf(log, sizeof log, "%s/chromium%d.log", tmp, k);
    snprintf(s->png, sizeof s->png, "%s/shot%d.png", tmp, k);
    snprintf(cmd, sizeof cmd,
             "timeout 120 '%s' --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader "
             "--disable-background-networking --disable-component-update --disable-sync --no-first-run "
             "--user-data-dir='%s' --enable-logging=stderr --virtual-time-budget=15000 --window-size=1280,800 "
             "--screenshot='%s' --dump-dom 'file://%s/run/view.html#t=%.4f&cam=orbit' >'%s' 2>'%s'",
             browser, prof, s->png, tmp, T, dom, log);
    double t0 = 0;
    {
        struct timespec ts;
        clock_gettime(CLOCK_MONOTONIC, &ts);
        t0 = (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
    }
    int rc = sh(cmd, NULL, 0);
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    printf("browser: t = %.4f s: chromium exit %d in %.1f s\n", T, rc, (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec - t0);
    size_t n;
    char *d = (char *)slurp(dom, &n), *l = (char *)slurp(log, &n);
    if (l) {
        for (char *p = l; (p = strstr(p, "CONSOLE")) != NULL; p++) {
            char *e = strchr(p, '\n');
            fprintf(stderr, "console: %.*s\n", e ? (int)(e - p) : 200, p);
            s->console_lines++;
        }
    }
    if (d) {
        s->state = dom_json(d, "subsim-state");
        s->pix = dom_json(d, "subsim-pixels");
        const char *e = strstr(d, "<pre id=\"subsim-error\">");
        if (e) snprintf(s->error, sizeof s->error, "%.*s", (int)strcspn(e + 23, "<"), e + 23);
    }
    free(d);
    free(l);
    return rc;
}

static int png_size(const char *path, long *w, long *h)
{
    size_t n;
    unsigned char *b = slurp(path, &n);
    int ok = b && n > 33 && !memcmp(b, "\x89PNG\r\n\x1a\n", 8) && !memcmp(b + 12, "IHDR", 4);
    if (ok) {
        *w = (long)b[16] << 24 | (long)b[17] << 16 | (long)b[18] << 8 | b[19];
        *h = (long)b[20] << 24 | (long)b[21] << 16 | (long)b[22] << 8 | b[23];
    }
    free(b);
    return ok ? 0 : -1;
}

/* The drawn free surface of each tank against its definition, computed here: NED depth of the
 * tank centre p (body) at the interpolated attitude, z_O + (R p)_z with R = Rz Ry Rx, plus the
 * interpolated level_m of tanks.csv; the fill = mass / (rho pi r^2 L). */
static void check_tanks(const Shot *s, const Traj *tr, const Tanks *tk, double T)
{
    static const double pos[2][3] = {{0.8712, 0, -0.06}, {-0.5688, 0, -0.06}}; /* bb2_emergency_rise.yaml */
    const double cap = 1025.0 * PI * 0.13 * 0.13 * 0.6; /* r 0.13 m, L 0.6 m */
    json_t *a = json_object_get(s->state, "tanks");
    SS_CHECK_EQ_INT("the page reports both tanks", 2, (long)json_array_size(a));
    const double ph = traj_at(tr, T, 4) * PI / 180, th = traj_at(tr, T, 5) * PI / 180;
    for (int j = 0; j < 2 && j < (int)json_array_size(a); j++) {
        json_t *o = json_array_get(a, (size_t)j);
        const double m = tank_at(tk, j, T, 2), lv = tank_at(tk, j, T, 3);
        /* third row of Rz(psi) Ry(theta) Rx(phi): (-sin th, cos th sin ph, cos th cos ph) */
        const double zc = traj_at(tr, T, 3) - sin(th) * pos[j][0] + cos(th) * sin(ph) * pos[j][1] + cos(th) * cos(ph) * pos[j][2];
        char w[128];
        snprintf(w, sizeof w, "tank %d fill at t = %.4f (mass / capacity)", j + 1, T);
        SS_CHECK_NEAR(w, m / cap, json_number_value(json_object_get(o, "fill")), 1e-5);
        if (m > 1e-6 * cap) {
            snprintf(w, sizeof w, "tank %d drawn free surface depth at t = %.4f (m)", j + 1, T);
            SS_CHECK_NEAR(w, zc + lv, json_number_value(json_object_get(o, "surface_z_m")), 2e-4);
        } else {
            snprintf(w, sizeof w, "tank %d empty at t = %.4f: no water drawn", j + 1, T);
            SS_CHECK(w, json_is_false(json_object_get(o, "water")));
        }
    }
}

static void check_state(const Shot *s, const Traj *tr, double T)
{
    static const char *keys[] = {"z_m", "roll_deg", "pitch_deg", "yaw_deg"};
    static const int col[] = {3, 4, 5, 6};
    static const double tol[] = {1e-4, 1e-3, 1e-3, 1e-3};
    SS_CHECK("subsim-state JSON in the DOM", s->state != NULL);
    if (!s->state) return;
    SS_CHECK_NEAR("state t_s = T", T, json_number_value(json_object_get(s->state, "t_s")), 1e-9);
    for (int k = 0; k < 4; k++) {
        char w[96];
        snprintf(w, sizeof w, "page %s at t = %.4f vs trajectory.csv (interpolated)", keys[k], T);
        SS_CHECK_NEAR(w, traj_at(tr, T, col[k]), json_number_value(json_object_get(s->state, keys[k])), tol[k]);
    }
}

/* Mean |luminance difference| of the two grids over the cells inside (inside = 1) or outside
 * (inside = 0, one cell of margin) the union of the two hull boxes. */
static double grid_diff(json_t *p1, json_t *p2, int inside)
{
    json_t *g1 = json_object_get(p1, "grid"), *g2 = json_object_get(p2, "grid");
    const int gx = (int)json_integer_value(json_array_get(json_object_get(p1, "grid_size"), 0));
    const int gy = (int)json_integer_value(json_array_get(json_object_get(p1, "grid_size"), 1));
    const double w = json_number_value(json_object_get(p1, "width")), h = json_number_value(json_object_get(p1, "height"));
    double sum = 0;
    long n = 0;
    for (int y = 0; y < gy; y++)
        for (int x = 0; x < gx; x++) {
            int in = 0, near = 0;
            for (int s = 0; s < 2; s++) {
                json_t *b = json_object_get(s ? p2 : p1, "hull_box");
                double x0 = json_number_value(json_array_get(b, 0)) * gx / w, y0 = json_number_value(json_array_get(b, 1)) * gy / h;
                double x1 = json_number_value(json_array_get(b, 2)) * gx / w, y1 = json_number_value(json_array_get(b, 3)) * gy / h;
                in |= x + 1 > x0 && x < x1 && y + 1 > y0 && y < y1;
                near |= x + 2 > x0 && x - 1 < x1 && y + 2 > y0 && y - 1 < y1;
            }
            if (inside ? !in : near) continue;
            sum += fabs(json_number_value(json_array_get(g1, (size_t)(y * gx + x))) -
                        json_number_value(json_array_get(g2, (size_t)(y * gx + x))));
            n++;
        }
    return n ? sum / (double)n : (double)NAN;
}

static int test_browser(void)
{
    const char *browser = find_browser();
    if (!browser) {
        printf("SKIP: no Chromium found (apt-get install chromium, or set SUBSIM_CHROMIUM): the browser test of "
               "view.html did not run\n");
        return SKIP;
    }
    const double dur = ss_test_quick() ? 1.0 : 2.5, T[2] = {0.155, dur - 0.145};
    if (short_run(dur) != 0) return 1;
    Traj tr;
    char p[1024];
    snprintf(p, sizeof p, "%s/run/trajectory.csv", tmp);
    SS_CHECK("trajectory.csv read back", traj_load(p, &tr) == 0);
    struct stat sb;
    snprintf(p, sizeof p, "%s/run/view.html", tmp);
    if (stat(p, &sb) != 0) {
        fprintf(stderr, "FAIL: %s not written (subsim built without three.js? apt-get install libjs-three and "
                        "reconfigure)\n", p);
        free(tr.r);
        return 1;
    }
    Tanks tk;
    snprintf(p, sizeof p, "%s/run/tanks.csv", tmp);
    SS_CHECK("tanks.csv read back", tanks_load(p, &tk) == 0);
    Shot s[2];
    for (int k = 0; k < 2; k++) {
        shot(browser, T[k], k, &s[k]);
        if (s[k].state && tk.n > 0) check_tanks(&s[k], &tr, &tk, T[k]);
        SS_CHECK_EQ_INT("no console message (INFO:CONSOLE lines)", 0, s[k].console_lines);
        if (s[k].error[0]) fprintf(stderr, "page error: %s\n", s[k].error);
        SS_CHECK("no page error", s[k].error[0] == '\0');
        check_state(&s[k], &tr, T[k]);
        SS_CHECK("subsim-pixels JSON in the DOM", s[k].pix != NULL);
        if (s[k].pix) {
            double other = json_number_value(json_object_get(s[k].pix, "other_fraction"));
            long colours = (long)json_integer_value(json_object_get(s[k].pix, "colours"));
            printf("browser: t = %.4f s: %.1f %% of the pixels unlike the corner's, %ld colours, checksum %lld\n", T[k],
                   100 * other, colours, (long long)json_integer_value(json_object_get(s[k].pix, "checksum")));
            SS_CHECK("canvas not blank: > 1 % of the pixels unlike the background", other > 0.01);
            SS_CHECK("canvas not blank: > 40 colours", colours > 40);
        }
        long w = 0, h = 0;
        SS_CHECK("screenshot is a PNG", png_size(s[k].png, &w, &h) == 0);
        SS_CHECK_EQ_INT("screenshot width", 1280, w);
        SS_CHECK_EQ_INT("screenshot height", 800, h);
    }
    if (s[0].pix && s[1].pix) {
        /* the hull moved forward about u (T1 - T0) = 2.2 m: its screen box moved, the picture
           changed where the hull was or is and nowhere else (fixed camera) */
        double cx[2];
        for (int k = 0; k < 2; k++) {
            json_t *b = json_object_get(s[k].pix, "hull_box");
            cx[k] = 0.5 * (json_number_value(json_array_get(b, 0)) + json_number_value(json_array_get(b, 2)));
        }
        printf("browser: hull box centre x %.1f -> %.1f px\n", cx[0], cx[1]);
        SS_CHECK("the hull moved right on the screen (bow to the right) by > 20 px", cx[1] - cx[0] > 20);
        const double din = grid_diff(s[0].pix, s[1].pix, 1), dout = grid_diff(s[0].pix, s[1].pix, 0);
        printf("browser: mean |luminance change| where the hull is/was %.2f, elsewhere %.3f\n", din, dout);
        SS_CHECK("the pictures differ where the hull moved (> 2 levels)", din > 2);
        SS_CHECK("... and not elsewhere (< 0.5 levels)", dout < 0.5);
        SS_CHECK("the two screenshots differ",
                 json_integer_value(json_object_get(s[0].pix, "checksum")) != json_integer_value(json_object_get(s[1].pix, "checksum")));
    }
    for (int k = 0; k < 2; k++) {
        json_decref(s[k].state);
        json_decref(s[k].pix);
    }
    free(tr.r);
    free(tk.r);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: test_viewer files|gltf|validator|browser SUBSIM SRC\n");
        return 2;
    }
    bin = argv[2];
    src = argv[3];
    const char *base = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
    snprintf(tmp, sizeof tmp, "%s/subsim_viewer_%s_XXXXXX", base, argv[1]);
    if (!mkdtemp(tmp)) {
        perror("mkdtemp");
        return 1;
    }
    int rc = 0;
    if (!strcmp(argv[1], "files")) test_files();
    else if (!strcmp(argv[1], "gltf")) test_gltf();
    else if (!strcmp(argv[1], "validator")) rc = test_validator();
    else if (!strcmp(argv[1], "browser")) rc = test_browser();
    else {
        fprintf(stderr, "unknown mode %s\n", argv[1]);
        rc = 2;
    }
    char cmd[700];
    if (!getenv("SUBSIM_KEEP_TEST_FILES")) {
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
        sh(cmd, NULL, 0);
    } else printf("files kept in %s\n", tmp);
    if (rc == SKIP) return SKIP;
    int f = ss_test_finish(argv[1]);
    return rc ? rc : f;
}
