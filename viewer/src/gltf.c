/* An animated glTF 2.0 binary (.glb) of a run: the hull (body of revolution, casing, sail,
 * X-stern planes) with its tanks, the floes and the buoy, the sea plane, ice sheet and seabed;
 * one animation with translation + rotation samplers per moving node.
 *
 * glTF is y-up (right-handed, metres). The one mapping from NED / FRD, here as in the page:
 *     glTF (X, Y, Z) = (north, -down, east),   body (x, y, z)_FRD -> (x, -z, y),
 * a proper rotation, so a quaternion (w, x, y, z)_NED becomes (w, x, -z, y). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "subsim_viewer/viewer.h"
#include "view_internal.h"

#define D2R (3.14159265358979323846 / 180.0)

typedef struct Glb {
    unsigned char *bin;
    size_t n, cap;
    json_t *views, *accessors, *materials;
    int mat_index[8];  /* the glTF index of each MAT_* once used, else -1 */
    int fail;
} Glb;

static int add_bytes(Glb *g, const void *p, size_t sz)
{
    if (g->fail) return -1;
    size_t need = g->n + sz + 4;
    if (need > g->cap) {
        size_t nc = g->cap ? g->cap : 65536;
        while (nc < need) nc *= 2;
        unsigned char *q = realloc(g->bin, nc);
        if (!q) {
            g->fail = 1;
            return -1;
        }
        g->bin = q;
        g->cap = nc;
    }
    memcpy(g->bin + g->n, p, sz);
    g->n += sz;
    while (g->n % 4) g->bin[g->n++] = 0;
    return 0;
}

/* A bufferView + accessor over `count` elements of `ncomp` floats (ctype 5126) or uint32 indices
 * (5125, ncomp 1); min/max computed from the stored data when with_bounds. Returns the accessor. */
static int accessor(Glb *g, const void *data, size_t count, int ncomp, int ctype, int target, int with_bounds)
{
    size_t off = g->n, sz = count * (size_t)ncomp * 4;
    if (add_bytes(g, data, sz) != 0) return -1;
    json_t *bv = json_object();
    json_object_set_new(bv, "buffer", json_integer(0));
    json_object_set_new(bv, "byteOffset", json_integer((json_int_t)off));
    json_object_set_new(bv, "byteLength", json_integer((json_int_t)sz));
    if (target) json_object_set_new(bv, "target", json_integer(target));
    json_array_append_new(g->views, bv);
    static const char *types[5] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
    json_t *a = json_object();
    json_object_set_new(a, "bufferView", json_integer((json_int_t)json_array_size(g->views) - 1));
    json_object_set_new(a, "componentType", json_integer(ctype));
    json_object_set_new(a, "count", json_integer((json_int_t)count));
    json_object_set_new(a, "type", json_string(types[ncomp]));
    if (with_bounds) {
        json_t *mn = json_array(), *mx = json_array();
        for (int c = 0; c < ncomp; c++) {
            double lo = INFINITY, hi = -INFINITY;
            for (size_t i = 0; i < count; i++) {
                double v = ctype == 5126 ? (double)((const float *)data)[i * (size_t)ncomp + (size_t)c]
                                         : (double)((const uint32_t *)data)[i * (size_t)ncomp + (size_t)c];
                lo = fmin(lo, v);
                hi = fmax(hi, v);
            }
            json_array_append_new(mn, ctype == 5126 ? json_real(lo) : json_integer((json_int_t)lo));
            json_array_append_new(mx, ctype == 5126 ? json_real(hi) : json_integer((json_int_t)hi));
        }
        json_object_set_new(a, "min", mn);
        json_object_set_new(a, "max", mx);
    }
    json_array_append_new(g->accessors, a);
    return (int)json_array_size(g->accessors) - 1;
}

/* FRD / NED point -> glTF */
static void map_pt(const float *p, float *o)
{
    o[0] = p[0];
    o[1] = -p[2];
    o[2] = p[1];
}

/* A primitive of mesh m (positions mapped, smooth vertex normals) with material mat. */
static json_t *primitive(Glb *g, const VwMesh *m, int mat)
{
    float *pos = malloc(sizeof(float) * 3 * (size_t)m->nv), *nrm = calloc((size_t)m->nv * 3, sizeof(float));
    if (!pos || !nrm) {
        free(pos);
        free(nrm);
        g->fail = 1;
        return NULL;
    }
    for (int i = 0; i < m->nv; i++) map_pt(m->pos + 3 * i, pos + 3 * i);
    for (int t = 0; t + 2 < m->ni; t += 3) {
        const float *a = pos + 3 * m->idx[t], *b = pos + 3 * m->idx[t + 1], *c = pos + 3 * m->idx[t + 2];
        float u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        float n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        for (int k = 0; k < 3; k++)
            for (int q = 0; q < 3; q++) nrm[3 * m->idx[t + k] + q] += n[q];
    }
    for (int i = 0; i < m->nv; i++) {
        float *n = nrm + 3 * i;
        double l = sqrt((double)(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]));
        if (l > 0) for (int q = 0; q < 3; q++) n[q] = (float)((double)n[q] / l);
        else n[1] = 1.0f;
    }
    int ap = accessor(g, pos, (size_t)m->nv, 3, 5126, 34962, 1);
    int an = accessor(g, nrm, (size_t)m->nv, 3, 5126, 34962, 0);
    int ai = accessor(g, m->idx, (size_t)m->ni, 1, 5125, 34963, 0);
    free(pos);
    free(nrm);
    if (ap < 0 || an < 0 || ai < 0) return NULL;
    json_t *p = json_object(), *at = json_object();
    json_object_set_new(at, "POSITION", json_integer(ap));
    json_object_set_new(at, "NORMAL", json_integer(an));
    json_object_set_new(p, "attributes", at);
    json_object_set_new(p, "indices", json_integer(ai));
    json_object_set_new(p, "material", json_integer(mat));
    json_object_set_new(p, "mode", json_integer(4));
    return p;
}

static json_t *material(const char *name, double r, double gr, double b, double a)
{
    json_t *m = json_object(), *pbr = json_object(), *c = json_array();
    json_object_set_new(m, "name", json_string(name));
    json_array_append_new(c, json_real(r));
    json_array_append_new(c, json_real(gr));
    json_array_append_new(c, json_real(b));
    json_array_append_new(c, json_real(a));
    json_object_set_new(pbr, "baseColorFactor", c);
    json_object_set_new(pbr, "metallicFactor", json_real(0.1));
    json_object_set_new(pbr, "roughnessFactor", json_real(0.6));
    json_object_set_new(m, "pbrMetallicRoughness", pbr);
    if (a < 1.0) json_object_set_new(m, "alphaMode", json_string("BLEND"));
    json_object_set_new(m, "doubleSided", json_true());
    return m;
}

enum { MAT_HULL, MAT_SAIL, MAT_TANK, MAT_SEA, MAT_ICE, MAT_SEABED, MAT_BUOY, N_MAT };

/* The glTF index of material id, added on first use (no unused material in the file). */
static int mat(Glb *g, int id)
{
    static const struct { const char *name; double c[4]; } defs[N_MAT] = {
        {"hull", {0.22, 0.24, 0.27, 1.0}},  {"sail and planes", {0.15, 0.16, 0.18, 1.0}},
        {"tank", {0.9, 0.9, 0.95, 0.3}},    {"sea", {0.1, 0.35, 0.6, 0.35}},
        {"ice", {0.92, 0.96, 1.0, 0.85}},   {"seabed", {0.55, 0.48, 0.35, 1.0}},
        {"buoy", {0.95, 0.45, 0.1, 1.0}}};
    if (g->mat_index[id] < 0) {
        json_array_append_new(g->materials, material(defs[id].name, defs[id].c[0], defs[id].c[1], defs[id].c[2], defs[id].c[3]));
        g->mat_index[id] = (int)json_array_size(g->materials) - 1;
    }
    return g->mat_index[id];
}

/* A flat quad or box of the world (NED corners lo..hi) as a mesh. */
static void world_box(VwMesh *m, const char *name, const double lo[3], const double hi[3], float *pbuf, unsigned *ibuf)
{
    static const unsigned f[36] = {0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3, 0, 4, 5, 0, 5, 1,
                                   2, 3, 7, 2, 7, 6, 0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5};
    snprintf(m->name, sizeof m->name, "%s", name);
    for (int n = 0; n < 8; n++) {
        pbuf[3 * n] = (float)((n & 1) ? hi[0] : lo[0]);
        pbuf[3 * n + 1] = (float)((n & 2) ? hi[1] : lo[1]);
        pbuf[3 * n + 2] = (float)((n & 4) ? hi[2] : lo[2]);
    }
    memcpy(ibuf, f, sizeof f);
    m->nv = 8;
    m->ni = 36;
    m->pos = pbuf;
    m->idx = ibuf;
}

static void quat_ned(double roll, double pitch, double yaw, double q[4])
{
    const double cr = cos(roll / 2), sr = sin(roll / 2), cp = cos(pitch / 2), sp = sin(pitch / 2);
    const double cy = cos(yaw / 2), sy = sin(yaw / 2);
    q[0] = cr * cp * cy + sr * sp * sy;
    q[1] = sr * cp * cy - cr * sp * sy;
    q[2] = cr * sp * cy + sr * cp * sy;
    q[3] = cr * cp * sy - sr * sp * cy;
}

/* glTF translation/rotation tracks from NED positions and quaternions (w x y z), with the
 * quaternions normalised and kept in one hemisphere along the track. */
static void track(const double *p, const double *q, long n, long pstride, long qstride, float *T, float *Q)
{
    float prev[4] = {1, 0, 0, 0};
    for (long i = 0; i < n; i++) {
        const double *a = p + i * pstride, *b = q + i * qstride;
        T[3 * i] = (float)a[0];
        T[3 * i + 1] = (float)-a[2];
        T[3 * i + 2] = (float)a[1];
        double l = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3]);
        if (!(l > 0)) l = 1;
        double g[4] = {b[1] / l, -b[3] / l, b[2] / l, b[0] / l}; /* glTF order x y z w */
        double dot = g[0] * (double)prev[0] + g[1] * (double)prev[1] + g[2] * (double)prev[2] + g[3] * (double)prev[3];
        if (i > 0 && dot < 0)
            for (int k = 0; k < 4; k++) g[k] = -g[k];
        for (int k = 0; k < 4; k++) prev[k] = Q[4 * i + k] = (float)g[k];
    }
}

static void add_channel(json_t *anim, Glb *g, int node, int tin, const float *T, const float *Q, long n)
{
    int at = accessor(g, T, (size_t)n, 3, 5126, 0, 0), aq = accessor(g, Q, (size_t)n, 4, 5126, 0, 0);
    if (at < 0 || aq < 0) return;
    json_t *samp = json_object_get(anim, "samplers"), *ch = json_object_get(anim, "channels");
    const char *path[2] = {"translation", "rotation"};
    int out[2] = {at, aq};
    for (int k = 0; k < 2; k++) {
        json_t *s = json_object(), *c = json_object(), *tg = json_object();
        json_object_set_new(s, "input", json_integer(tin));
        json_object_set_new(s, "output", json_integer(out[k]));
        json_object_set_new(s, "interpolation", json_string("LINEAR"));
        json_array_append_new(samp, s);
        json_object_set_new(tg, "node", json_integer(node));
        json_object_set_new(tg, "path", json_string(path[k]));
        json_object_set_new(c, "sampler", json_integer((json_int_t)json_array_size(samp) - 1));
        json_object_set_new(c, "target", tg);
        json_array_append_new(ch, c);
    }
}

static json_t *node_mesh(json_t *meshes, const char *name, json_t *prims)
{
    json_t *m = json_object();
    json_object_set_new(m, "name", json_string(name));
    json_object_set_new(m, "primitives", prims);
    json_array_append_new(meshes, m);
    json_t *nd = json_object();
    json_object_set_new(nd, "name", json_string(name));
    json_object_set_new(nd, "mesh", json_integer((json_int_t)json_array_size(meshes) - 1));
    return nd;
}

/* The static world: sea plane over the track, ice sheet, seabed. */
static void world_nodes(Glb *g, const json_t *scene, const VwRun *r, json_t *meshes, json_t *nodes)
{
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (long i = 0; i < r->n; i++) {
        x0 = fmin(x0, r->x[i]);
        x1 = fmax(x1, r->x[i]);
        y0 = fmin(y0, r->y[i]);
        y1 = fmax(y1, r->y[i]);
    }
    const double pad = 10.0;
    float pb[24];
    unsigned ib[36];
    VwMesh m;
    const double sea = json_number_value(json_object_get(json_object_get(scene, "sea"), "z_m"));
    {
        double lo[3] = {x0 - pad, y0 - pad, sea}, hi[3] = {x1 + pad, y1 + pad, sea + 0.001};
        world_box(&m, "sea", lo, hi, pb, ib);
        json_t *pr = json_array();
        json_array_append_new(pr, primitive(g, &m, mat(g, MAT_SEA)));
        json_array_append_new(nodes, node_mesh(meshes, "sea", pr));
    }
    const json_t *ice = json_object_get(scene, "ice");
    if (json_is_object(ice)) {
        const json_t *xr = json_object_get(ice, "x_range_m"), *yr = json_object_get(ice, "y_range_m");
        double zu = json_number_value(json_object_get(ice, "underside_z_m"));
        double th = json_number_value(json_object_get(ice, "thickness_m"));
        double lo[3] = {fmax(json_number_value(json_array_get(xr, 0)), x0 - 50),
                        fmax(json_number_value(json_array_get(yr, 0)), y0 - 50), zu - th};
        double hi[3] = {fmin(json_number_value(json_array_get(xr, 1)), x1 + 50),
                        fmin(json_number_value(json_array_get(yr, 1)), y1 + 50), zu};
        world_box(&m, "ice", lo, hi, pb, ib);
        json_t *pr = json_array();
        json_array_append_new(pr, primitive(g, &m, mat(g, MAT_ICE)));
        json_array_append_new(nodes, node_mesh(meshes, "ice", pr));
    }
    const json_t *sb = json_object_get(scene, "seabed");
    if (json_is_object(sb)) {
        double z = json_number_value(json_object_get(sb, "z_m"));
        double lo[3] = {x0 - pad, y0 - pad, z}, hi[3] = {x1 + pad, y1 + pad, z + 0.05};
        world_box(&m, "seabed", lo, hi, pb, ib);
        json_t *pr = json_array();
        json_array_append_new(pr, primitive(g, &m, mat(g, MAT_SEABED)));
        json_array_append_new(nodes, node_mesh(meshes, "seabed", pr));
    }
}

/* Assembles the GLB: header, JSON chunk (space-padded), BIN chunk (zero-padded). */
static int write_glb(const char *path, const char *js, const Glb *g, char *msg, size_t mn)
{
    size_t jl = strlen(js), jpad = (4 - jl % 4) % 4, bl = g->n;
    size_t total = 12 + 8 + jl + jpad + 8 + bl;
    if (total > 0xffffffffu) {
        snprintf(msg, mn, "the glTF binary would exceed 4 GiB");
        return 1;
    }
    uint32_t hdr[5] = {0x46546C67u, 2u, (uint32_t)total, (uint32_t)(jl + jpad), 0x4E4F534Au};
    uint32_t bh[2] = {(uint32_t)bl, 0x004E4942u};
    static const char spaces[4] = {' ', ' ', ' ', ' '};
    const void *parts[5] = {hdr, js, spaces, bh, g->bin};
    size_t sizes[5] = {sizeof hdr, jl, jpad, sizeof bh, bl};
    return vw_write_atomic(path, parts, sizes, 5, msg, mn);
}

static int export_glb(const char *dir, const char *out_path, char *msg, size_t mn)
{
    char sp[1200];
    snprintf(sp, sizeof sp, "%s/scene.json", dir);
    json_t *scene = vw_load_json(sp, msg, mn);
    if (!scene) return 2;
    VwRun r;
    int rc = vw_run_load(&r, dir, NULL, msg, mn);
    VwMeshes m;
    if (rc == 0 && (rc = vw_meshes_build(scene, &m, msg, mn)) != 0) vw_run_free(&r);
    if (rc != 0) {
        json_decref(scene);
        return rc;
    }
    Glb g = {0};
    g.views = json_array();
    g.accessors = json_array();
    json_t *root = json_object(), *asset = json_object(), *meshes = json_array(), *nodes = json_array();
    json_t *anim = json_object();
    g.materials = json_array();
    for (int k = 0; k < 8; k++) g.mat_index[k] = -1;
    json_object_set_new(asset, "version", json_string("2.0"));
    json_object_set_new(asset, "generator", json_string("subsim export --gltf"));
    json_object_set_new(root, "asset", asset);
    /* the boat: hull parts and tank shells in one mesh */
    json_t *pr = json_array();
    for (int i = 0; i < m.n_hull; i++) json_array_append_new(pr, primitive(&g, &m.hull[i], mat(&g, i == 0 || i == 1 ? MAT_HULL : MAT_SAIL)));
    for (int i = 0; i < m.n_tanks; i++) json_array_append_new(pr, primitive(&g, &m.tank[i], mat(&g, MAT_TANK)));
    json_array_append_new(nodes, node_mesh(meshes, "boat", pr));
    /* the time input, shared by every sampler */
    float *tin = malloc(sizeof(float) * (size_t)r.n), *T = malloc(sizeof(float) * 3 * (size_t)r.n);
    float *Q = malloc(sizeof(float) * 4 * (size_t)r.n);
    double *P = malloc(sizeof(double) * 3 * (size_t)r.n), *q = malloc(sizeof(double) * 4 * (size_t)r.n);
    if (!tin || !T || !Q || !P || !q) g.fail = 1;
    json_object_set_new(anim, "name", json_string("run"));
    json_object_set_new(anim, "samplers", json_array());
    json_object_set_new(anim, "channels", json_array());
    int ti = -1;
    if (!g.fail) {
        const float t0 = (float)r.t[0];
        for (long i = 0; i < r.n; i++) tin[i] = (float)r.t[i] - t0;
        for (long i = 1; i < r.n; i++) /* float rounding must keep the times strictly increasing */
            if (!(tin[i] > tin[i - 1])) tin[i] = nextafterf(tin[i - 1], INFINITY);
        ti = accessor(&g, tin, (size_t)r.n, 1, 5126, 0, 1);
        for (long i = 0; i < r.n; i++) {
            P[3 * i] = r.x[i];
            P[3 * i + 1] = r.y[i];
            P[3 * i + 2] = r.z[i];
            quat_ned(r.roll[i] * D2R, r.pitch[i] * D2R, r.yaw[i] * D2R, q + 4 * i);
        }
        track(P, q, r.n, 3, 4, T, Q);
        add_channel(anim, &g, 0, ti, T, Q, r.n);
    }
    for (int b = 0; !g.fail && b < m.n_bodies; b++) {
        json_t *bp = json_array();
        const char *nm = json_string_value(json_object_get(json_array_get(json_object_get(scene, "bodies"), (size_t)b), "kind"));
        json_array_append_new(bp, primitive(&g, &m.body[b], mat(&g, nm && !strcmp(nm, "buoy") ? MAT_BUOY : MAT_ICE)));
        json_t *nd = node_mesh(meshes, m.body[b].name, bp);
        const int node = (int)json_array_size(nodes);
        json_array_append_new(nodes, nd);
        if (r.body_pose && b < r.n_bodies) {
            track(r.body_pose + 7 * b, r.body_pose + 7 * b + 3, r.n, 7 * r.n_bodies, 7 * r.n_bodies, T, Q);
            add_channel(anim, &g, node, ti, T, Q, r.n);
        } else { /* no poses written: at its start */
            double p[3] = {0, 0, 0};
            json_t *a = json_object_get(json_array_get(json_object_get(scene, "bodies"), (size_t)b), "position_m");
            for (int k = 0; k < 3; k++) p[k] = json_number_value(json_array_get(a, (size_t)k));
            json_t *tr = json_array();
            json_array_append_new(tr, json_real(p[0]));
            json_array_append_new(tr, json_real(-p[2]));
            json_array_append_new(tr, json_real(p[1]));
            json_object_set_new(nd, "translation", tr);
        }
    }
    if (!g.fail) world_nodes(&g, scene, &r, meshes, nodes);
    free(tin);
    free(T);
    free(Q);
    free(P);
    free(q);
    json_t *sc = json_object(), *scn = json_array(), *sn = json_array();
    for (size_t i = 0; i < json_array_size(nodes); i++) json_array_append_new(sn, json_integer((json_int_t)i));
    json_object_set_new(sc, "name", json_string_value(json_object_get(scene, "scenario")) ? json_string(json_string_value(json_object_get(scene, "scenario"))) : json_string("subsim"));
    json_object_set_new(sc, "nodes", sn);
    json_array_append_new(scn, sc);
    json_object_set_new(root, "scene", json_integer(0));
    json_object_set_new(root, "scenes", scn);
    json_object_set_new(root, "nodes", nodes);
    json_object_set_new(root, "meshes", meshes);
    json_object_set_new(root, "materials", g.materials);
    json_t *anims = json_array();
    json_array_append_new(anims, anim);
    json_object_set_new(root, "animations", anims);
    json_object_set_new(root, "accessors", g.accessors);
    json_object_set_new(root, "bufferViews", g.views);
    json_t *bufs = json_array(), *buf = json_object();
    json_object_set_new(buf, "byteLength", json_integer((json_int_t)g.n));
    json_array_append_new(bufs, buf);
    json_object_set_new(root, "buffers", bufs);
    vw_meshes_free(&m);
    vw_run_free(&r);
    json_decref(scene);
    char *js = g.fail ? NULL : json_dumps(root, JSON_COMPACT | JSON_REAL_PRECISION(17));
    json_decref(root);
    if (!js) rc = 1, snprintf(msg, mn, "out of memory building the glTF");
    else rc = write_glb(out_path, js, &g, msg, mn);
    free(js);
    free(g.bin);
    return rc;
}

ssStatus ss_view_export_glb(const char *dir, const char *out_path, ssError *err)
{
    char msg[1400] = "";
    return vw_status(export_glb(dir, out_path, msg, sizeof msg), msg, err);
}
