/* Floaters: any closed shape as volume cells (tank.h machinery), its submerged part below the
 * calm sea, buoyancy at the submerged centroid and a simple drag. See subsim/floater.h.
 *
 * Tank coordinates: the cell model wants its shape centred on the bounding box (tank.h). BOX and
 * CYLINDER are the tank module's own shapes (already centred); SPHERE, CAPSULE and MESH are
 * CUSTOM shapes whose line_intervals callbacks live here. A mesh is shifted by the centre of its
 * bounding box (shift[]), so body point = position + Rs (tank point + shift). */
#include "subsim/floater.h"
#include "subsim/tank.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ss_math.h"

/* ---- custom shapes -------------------------------------------------------------------------- */

typedef struct Mesh {
    double *v;          /* 3 nv, mesh coordinates */
    int *tri;           /* 3 nt */
    int nv, nt;
    double shift[3];    /* bounding-box centre, mesh coordinates */
    double lo[3], hi[3];/* bounding box, tank coordinates (centred) */
    double volume;
    double jitter;      /* line offset that keeps query lines off edges and vertices, m */
} Mesh;

typedef struct Round {  /* sphere (length 0) or capsule */
    double r, len;
    int axis;
} Round;

struct ssFloater {
    ssFloaterDef def;
    ssTank *tank;
    ssShape shape;       /* the tank's shape (ops_self points into this struct) */
    Round round;
    Mesh mesh;
    ssShapeOps ops;
    double shift[3];     /* tank coordinates -> shape coordinates */
    double half[3];      /* half extents of the tank's bounding box */
    double volume;
    double centroid_b[3];/* whole-shape centroid, body axes */
    double inertia_b[3][3];
    double L2;           /* tr(I)/(2V), m^2 */
    double area[3];      /* projected areas on the shape-axis planes */
};

static void round_bounds(const void *self, double lo[3], double hi[3])
{
    const Round *s = self;
    for (int i = 0; i < 3; i++) {
        double h = s->r + (i == s->axis ? 0.5 * s->len : 0.0);
        lo[i] = -h;
        hi[i] = h;
    }
}

static double round_volume(const void *self)
{
    const Round *s = self;
    return SS_PI * s->r * s->r * (s->len + 4.0 / 3.0 * s->r);
}

/* The capsule is the set of points within r of the segment |x_axis| <= len/2 (a sphere when len
 * = 0). A line along `axis` through (a, b): along the capsule axis it crosses [-len/2 - w,
 * len/2 + w] with w = sqrt(r^2 - rho^2); across, the distance of the line from the segment is
 * |u| with the axial coordinate clamped, giving a chord of the sphere around the closest point. */
static int round_line_intervals(const void *self, int axis, double a, double b, double *t, int max)
{
    const Round *s = self;
    const double h = 0.5 * s->len;
    double lo, hi;
    if (axis < 0 || axis > 2) return 0;
    if (axis == s->axis) {
        double q = s->r * s->r - a * a - b * b;
        if (!(q >= 0.0)) return 0;
        double w = sqrt(q);
        lo = -h - w;
        hi = h + w;
    } else {
        int ia = (axis + 1) % 3;
        double axial = (ia == s->axis) ? a : b;
        double u = (ia == s->axis) ? b : a;
        double da = fabs(axial) > h ? fabs(axial) - h : 0.0;
        double q = s->r * s->r - da * da - u * u;
        if (!(q >= 0.0)) return 0;
        double w = sqrt(q);
        lo = -w;
        hi = w;
    }
    if (max >= 1) {
        t[0] = lo;
        t[1] = hi;
    }
    return 1;
}

static void mesh_bounds(const void *self, double lo[3], double hi[3])
{
    const Mesh *m = self;
    for (int i = 0; i < 3; i++) {
        lo[i] = m->lo[i];
        hi[i] = m->hi[i];
    }
}

static double mesh_volume(const void *self) { return ((const Mesh *)self)->volume; }

static int cmp_double(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;
    return (a > b) - (a < b);
}

/* Crossings of the line with every triangle (2-D barycentric test in the plane normal to the
 * axis), sorted and paired inside/outside. The query point is nudged by `jitter` so that a line
 * never runs exactly through an edge or a vertex (where two triangles would both count it). */
static int mesh_line_intervals(const void *self, int axis, double a, double b, double *t, int max)
{
    const Mesh *m = self;
    if (axis < 0 || axis > 2) return 0;
    const int ia = (axis + 1) % 3, ib = (axis + 2) % 3;
    const double pa = a + m->shift[ia] + m->jitter, pb = b + m->shift[ib] + 0.7548776662 * m->jitter;
    enum { NSTACK = 256 };
    double stack[NSTACK], *xs = stack;
    int cap = NSTACK, n = 0;
    for (int k = 0; k < m->nt; k++) {
        const double *p0 = m->v + 3 * m->tri[3 * k], *p1 = m->v + 3 * m->tri[3 * k + 1],
                     *p2 = m->v + 3 * m->tri[3 * k + 2];
        double x0 = p0[ia], y0 = p0[ib], x1 = p1[ia], y1 = p1[ib], x2 = p2[ia], y2 = p2[ib];
        double d = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
        if (d == 0.0) continue; /* parallel to the line */
        double l1 = ((pa - x0) * (y2 - y0) - (x2 - x0) * (pb - y0)) / d;
        double l2 = ((x1 - x0) * (pb - y0) - (pa - x0) * (y1 - y0)) / d;
        double l0 = 1.0 - l1 - l2;
        if (l0 < 0.0 || l1 < 0.0 || l2 < 0.0) continue;
        if (n == cap) {
            double *nx = malloc(sizeof *nx * (size_t)cap * 2);
            if (!nx) break;
            memcpy(nx, xs, sizeof *nx * (size_t)n);
            if (xs != stack) free(xs);
            xs = nx;
            cap *= 2;
        }
        xs[n++] = l0 * p0[axis] + l1 * p1[axis] + l2 * p2[axis] - m->shift[axis];
    }
    qsort(xs, (size_t)n, sizeof *xs, cmp_double);
    int ni = n / 2;
    for (int i = 0; i < ni && i < max; i++) {
        t[2 * i] = xs[2 * i];
        t[2 * i + 1] = xs[2 * i + 1];
    }
    if (xs != stack) free(xs);
    return ni;
}

/* ---- definition ----------------------------------------------------------------------------- */

ssFloaterDef ss_default_floater_def(void)
{
    ssFloaterDef d;
    memset(&d, 0, sizeof d);
    d.shape = SS_FLOATER_BOX;
    d.size[0] = d.size[1] = d.size[2] = 1.0;
    d.radius = 0.5;
    d.length = 1.0;
    d.axis = 2;
    for (int i = 0; i < 3; i++) {
        d.rotation[i][i] = 1.0;
        d.grid[i] = 16;
    }
    d.water_density = 1025.0;
    d.gravity = 9.81;
    d.drag_cd = 1.0;
    d.linear_damping = 0.5;
    d.angular_damping = 0.5;
    return d;
}

static int pos_fin(double v) { return isfinite(v) && v > 0.0; }
static int nonneg_fin(double v) { return isfinite(v) && v >= 0.0; }

typedef struct Edge { int u, v; } Edge;

static int cmp_edge(const void *pa, const void *pb)
{
    const Edge *a = pa, *b = pb;
    if (a->u != b->u) return (a->u > b->u) - (a->u < b->u);
    return (a->v > b->v) - (a->v < b->v);
}

/* Copies and checks the mesh: indices in range, no degenerate triangle, every directed edge once
 * and its reverse once (closed, consistently oriented), non-zero signed volume (a clockwise
 * mesh is flipped). */
static ssStatus mesh_build(Mesh *m, const ssFloaterDef *d, ssError *err)
{
    if (!d->vertices || d->n_vertices < 4)
        return ss_error_set(err, SS_ERR_INVALID, "floater.vertices",
                            "a mesh needs at least 4 vertices (got %d%s)", d->n_vertices,
                            d->vertices ? "" : ", vertices NULL");
    if (!d->triangles || d->n_triangles < 4)
        return ss_error_set(err, SS_ERR_INVALID, "floater.triangles",
                            "a closed mesh needs at least 4 triangles (got %d%s)", d->n_triangles,
                            d->triangles ? "" : ", triangles NULL");
    if (d->n_vertices > 10000000 || d->n_triangles > 10000000)
        return ss_error_set(err, SS_ERR_INVALID, "floater.triangles",
                            "mesh of %d vertices, %d triangles: at most 1e7 each", d->n_vertices,
                            d->n_triangles);
    m->nv = d->n_vertices;
    m->nt = d->n_triangles;
    m->v = malloc(sizeof *m->v * 3 * (size_t)m->nv);
    m->tri = malloc(sizeof *m->tri * 3 * (size_t)m->nt);
    Edge *e = malloc(sizeof *e * 3 * (size_t)m->nt);
    if (!m->v || !m->tri || !e) {
        free(e);
        return ss_error_set(err, SS_ERR_NOMEM, "floater.mesh", "out of memory copying the mesh");
    }
    memcpy(m->v, d->vertices, sizeof *m->v * 3 * (size_t)m->nv);
    memcpy(m->tri, d->triangles, sizeof *m->tri * 3 * (size_t)m->nt);
    ssStatus st = SS_OK;
    for (int i = 0; i < 3 * m->nv && st == SS_OK; i++)
        if (!isfinite(m->v[i]))
            st = ss_error_set(err, SS_ERR_INVALID, "floater.vertices",
                              "vertex %d coordinate %d = %g: must be finite", i / 3, i % 3, m->v[i]);
    for (int k = 0; k < m->nt && st == SS_OK; k++) {
        int *q = m->tri + 3 * k;
        for (int j = 0; j < 3 && st == SS_OK; j++)
            if (q[j] < 0 || q[j] >= m->nv)
                st = ss_error_set(err, SS_ERR_INVALID, "floater.triangles",
                                  "triangle %d vertex index %d = %d: must be in [0, %d)", k, j,
                                  q[j], m->nv);
        if (st == SS_OK && (q[0] == q[1] || q[1] == q[2] || q[0] == q[2]))
            st = ss_error_set(err, SS_ERR_INVALID, "floater.triangles",
                              "triangle %d (%d, %d, %d) repeats a vertex", k, q[0], q[1], q[2]);
        for (int j = 0; j < 3; j++) {
            e[3 * k + j].u = q[j];
            e[3 * k + j].v = q[(j + 1) % 3];
        }
    }
    const size_t ne = 3 * (size_t)m->nt;
    if (st == SS_OK) {
        qsort(e, ne, sizeof *e, cmp_edge);
        for (size_t i = 0; i < ne && st == SS_OK; i++) {
            if (i + 1 < ne && !cmp_edge(&e[i], &e[i + 1]))
                st = ss_error_set(err, SS_ERR_INVALID, "floater.mesh",
                                  "edge %d -> %d is used twice in the same direction: the mesh is "
                                  "not consistently oriented (or not manifold)", e[i].u, e[i].v);
            Edge r = {e[i].v, e[i].u};
            if (st == SS_OK && !bsearch(&r, e, ne, sizeof *e, cmp_edge))
                st = ss_error_set(err, SS_ERR_INVALID, "floater.mesh",
                                  "edge %d -> %d has no opposite edge: the mesh is not closed",
                                  e[i].u, e[i].v);
        }
    }
    free(e);
    if (st != SS_OK) return st;
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (int i = 0; i < m->nv; i++)
        for (int j = 0; j < 3; j++) {
            lo[j] = fmin(lo[j], m->v[3 * i + j]);
            hi[j] = fmax(hi[j], m->v[3 * i + j]);
        }
    double ext = 0.0;
    for (int j = 0; j < 3; j++) {
        m->shift[j] = 0.5 * (lo[j] + hi[j]);
        m->lo[j] = lo[j] - m->shift[j];
        m->hi[j] = hi[j] - m->shift[j];
        ext = fmax(ext, hi[j] - lo[j]);
    }
    /* signed volume by the divergence theorem, about the box centre (less cancellation) */
    double vol = 0.0;
    for (int k = 0; k < m->nt; k++) {
        double p[3][3];
        for (int j = 0; j < 3; j++)
            for (int c = 0; c < 3; c++) p[j][c] = m->v[3 * m->tri[3 * k + j] + c] - m->shift[c];
        double cr[3];
        ss_v3_cross(p[1], p[2], cr);
        vol += ss_v3_dot(p[0], cr) / 6.0;
    }
    if (!(fabs(vol) > 1e-12 * ext * ext * ext) || !isfinite(vol))
        return ss_error_set(err, SS_ERR_INVALID, "floater.mesh",
                            "the mesh encloses volume %g m^3: it must enclose a solid", vol);
    if (vol < 0.0) { /* clockwise: flip every triangle */
        for (int k = 0; k < m->nt; k++) {
            int tmp = m->tri[3 * k + 1];
            m->tri[3 * k + 1] = m->tri[3 * k + 2];
            m->tri[3 * k + 2] = tmp;
        }
        vol = -vol;
    }
    m->volume = vol;
    m->jitter = 1.234567890123e-9 * ext;
    return SS_OK;
}

static ssStatus validate(const ssFloaterDef *d, ssError *err)
{
    if (!d) return ss_error_set(err, SS_ERR_INVALID, "floater", "floater definition is NULL");
    switch (d->shape) {
    case SS_FLOATER_BOX:
        for (int i = 0; i < 3; i++)
            if (!pos_fin(d->size[i]))
                return ss_error_set(err, SS_ERR_INVALID, i == 0 ? "floater.size[0]" : i == 1 ? "floater.size[1]" : "floater.size[2]",
                                    "floater.size[%d] = %g m: a box edge must be a positive finite length", i, d->size[i]);
        break;
    case SS_FLOATER_SPHERE:
    case SS_FLOATER_CYLINDER:
    case SS_FLOATER_CAPSULE:
        if (!pos_fin(d->radius))
            return ss_error_set(err, SS_ERR_INVALID, "floater.radius",
                                "floater.radius = %g m: must be a positive finite length", d->radius);
        if (d->shape == SS_FLOATER_CYLINDER && !pos_fin(d->length))
            return ss_error_set(err, SS_ERR_INVALID, "floater.length",
                                "floater.length = %g m: a cylinder needs a positive finite length", d->length);
        if (d->shape == SS_FLOATER_CAPSULE && !nonneg_fin(d->length))
            return ss_error_set(err, SS_ERR_INVALID, "floater.length",
                                "floater.length = %g m: a capsule needs a finite length >= 0", d->length);
        if (d->shape != SS_FLOATER_SPHERE && (d->axis < 0 || d->axis > 2))
            return ss_error_set(err, SS_ERR_INVALID, "floater.axis",
                                "floater.axis = %d: must be 0 (x), 1 (y) or 2 (z)", d->axis);
        break;
    case SS_FLOATER_MESH:
        break; /* checked by mesh_build */
    default:
        return ss_error_set(err, SS_ERR_INVALID, "floater.shape",
                            "floater.shape = %d: must be BOX (0), SPHERE (1), CYLINDER (2), "
                            "CAPSULE (3) or MESH (4)", (int)d->shape);
    }
    for (int i = 0; i < 3; i++) {
        if (d->grid[i] < 1 || d->grid[i] > 1024)
            return ss_error_set(err, SS_ERR_INVALID, "floater.grid",
                                "floater.grid[%d] = %d: must be in [1, 1024]", i, d->grid[i]);
        if (!isfinite(d->position[i]))
            return ss_error_set(err, SS_ERR_INVALID, "floater.position",
                                "floater.position[%d] = %g m: must be finite", i, d->position[i]);
        if (!isfinite(d->current[i]))
            return ss_error_set(err, SS_ERR_INVALID, "floater.current",
                                "floater.current[%d] = %g m/s: must be finite", i, d->current[i]);
    }
    double RtR_err = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = 0.0;
            for (int k = 0; k < 3; k++) s += d->rotation[k][i] * d->rotation[k][j];
            RtR_err = fmax(RtR_err, fabs(s - (i == j ? 1.0 : 0.0)));
        }
    const double (*Rs)[3] = d->rotation;
    double det = Rs[0][0] * (Rs[1][1] * Rs[2][2] - Rs[1][2] * Rs[2][1]) -
                 Rs[0][1] * (Rs[1][0] * Rs[2][2] - Rs[1][2] * Rs[2][0]) +
                 Rs[0][2] * (Rs[1][0] * Rs[2][1] - Rs[1][1] * Rs[2][0]);
    if (!(RtR_err < 1e-9) || !(det > 0.0))
        return ss_error_set(err, SS_ERR_INVALID, "floater.rotation",
                            "floater.rotation is not a proper rotation (|R^T R - 1| = %g, det %g)",
                            RtR_err, det);
    if (!pos_fin(d->water_density))
        return ss_error_set(err, SS_ERR_INVALID, "floater.water_density",
                            "floater.water_density = %g kg/m^3: must be positive", d->water_density);
    if (!nonneg_fin(d->gravity))
        return ss_error_set(err, SS_ERR_INVALID, "floater.gravity",
                            "floater.gravity = %g m/s^2: must be finite and >= 0", d->gravity);
    if (!isfinite(d->sea_z))
        return ss_error_set(err, SS_ERR_INVALID, "floater.sea_z", "floater.sea_z = %g m: must be finite", d->sea_z);
    const struct { const char *n; double v; } c[3] = {{"floater.drag_cd", d->drag_cd},
        {"floater.linear_damping", d->linear_damping}, {"floater.angular_damping", d->angular_damping}};
    for (int i = 0; i < 3; i++)
        if (!nonneg_fin(c[i].v))
            return ss_error_set(err, SS_ERR_INVALID, c[i].n, "%s = %g: must be finite and >= 0", c[i].n, c[i].v);
    return SS_OK;
}

void ss_floater_destroy(ssFloater *f)
{
    if (!f) return;
    ss_tank_destroy(f->tank);
    free(f->mesh.v);
    free(f->mesh.tri);
    free(f);
}

/* body point of a tank-coordinate point */
static void tank_to_body(const ssFloater *f, const double t[3], double b[3])
{
    double s[3] = {t[0] + f->shift[0], t[1] + f->shift[1], t[2] + f->shift[2]}, r[3];
    ss_m3_mulv(SS_CM3(f->def.rotation), s, r);
    for (int i = 0; i < 3; i++) b[i] = f->def.position[i] + r[i];
}

ssFloater *ss_floater_create(const ssFloaterDef *def, ssError *err)
{
    if (validate(def, err) != SS_OK) return NULL;
    ssFloater *f = calloc(1, sizeof *f);
    if (!f) {
        ss_error_set(err, SS_ERR_NOMEM, "floater", "out of memory");
        return NULL;
    }
    f->def = *def;
    memset(&f->shape, 0, sizeof f->shape);
    switch (def->shape) {
    case SS_FLOATER_BOX:
        f->shape = ss_shape_box(def->size[0], def->size[1], def->size[2]);
        break;
    case SS_FLOATER_CYLINDER:
        f->shape = ss_shape_cylinder(def->radius, def->length, def->axis);
        break;
    case SS_FLOATER_SPHERE:
    case SS_FLOATER_CAPSULE:
        f->round.r = def->radius;
        f->round.len = def->shape == SS_FLOATER_CAPSULE ? def->length : 0.0;
        f->round.axis = def->shape == SS_FLOATER_CAPSULE ? def->axis : 2;
        f->ops = (ssShapeOps){round_bounds, round_volume, round_line_intervals, NULL};
        f->shape.type = SS_SHAPE_CUSTOM;
        f->shape.ops = &f->ops;
        f->shape.ops_self = &f->round;
        break;
    case SS_FLOATER_MESH:
        if (mesh_build(&f->mesh, def, err) != SS_OK) {
            ss_floater_destroy(f);
            return NULL;
        }
        f->def.vertices = f->mesh.v;
        f->def.triangles = f->mesh.tri;
        for (int i = 0; i < 3; i++) f->shift[i] = f->mesh.shift[i];
        f->ops = (ssShapeOps){mesh_bounds, mesh_volume, mesh_line_intervals, NULL};
        f->shape.type = SS_SHAPE_CUSTOM;
        f->shape.ops = &f->ops;
        f->shape.ops_self = &f->mesh;
        break;
    }
    ssTankDef td = ss_default_tank_def();
    td.shape = f->shape;
    for (int i = 0; i < 3; i++) td.grid[i] = def->grid[i];
    td.density = 1.0; /* mass == volume; inertia per unit density */
    f->tank = ss_tank_create(&td, err);
    if (!f->tank) {
        ss_floater_destroy(f);
        return NULL;
    }
    /* the tank copied the shape: the tank's callbacks get its own copy's self pointer for BOX
       and CYLINDER; CUSTOM self pointers point into *f, which lives as long as the tank */
    f->volume = ss_tank_capacity(f->tank);
    const ssWaterProps *full = ss_tank_full(f->tank);
    tank_to_body(f, full->com, f->centroid_b);
    double tmp[3][3];
    ss_m3_mul(SS_CM3(def->rotation), SS_CM3(full->inertia), tmp);
    ss_m3_mul_bt(SS_CM3(tmp), SS_CM3(def->rotation), f->inertia_b);
    f->L2 = (f->inertia_b[0][0] + f->inertia_b[1][1] + f->inertia_b[2][2]) / (2.0 * f->volume);
    /* bounds and projected areas, sampled on 64 x 64 columns per axis */
    const ssShapeOps *ops = f->shape.type == SS_SHAPE_CUSTOM ? f->shape.ops : NULL;
    double lo[3], hi[3];
    if (ops) ops->bounds(f->shape.ops_self, lo, hi);
    else if (def->shape == SS_FLOATER_BOX)
        for (int i = 0; i < 3; i++) lo[i] = -(hi[i] = 0.5 * def->size[i]);
    else
        for (int i = 0; i < 3; i++) lo[i] = -(hi[i] = i == def->axis ? 0.5 * def->length : def->radius);
    for (int i = 0; i < 3; i++) f->half[i] = 0.5 * (hi[i] - lo[i]);
    enum { NS = 64 };
    for (int ax = 0; ax < 3; ax++) {
        const int ia = (ax + 1) % 3, ib = (ax + 2) % 3;
        const double ha = (hi[ia] - lo[ia]) / NS, hb = (hi[ib] - lo[ib]) / NS;
        long hits = 0;
        for (int i = 0; i < NS; i++)
            for (int j = 0; j < NS; j++) {
                const double a = lo[ia] + (i + 0.5) * ha, b = lo[ib] + (j + 0.5) * hb;
                int n;
                double t[2];
                if (ops) n = ops->line_intervals(f->shape.ops_self, ax, a, b, t, 1);
                else if (def->shape == SS_FLOATER_BOX) n = 1;
                else if (ax == def->axis) n = a * a + b * b <= def->radius * def->radius;
                else {
                    double u = ((ax + 1) % 3 == def->axis) ? b : a;
                    n = fabs(u) <= def->radius;
                }
                hits += n > 0;
            }
        f->area[ax] = (double)hits * ha * hb;
    }
    return f;
}

const ssFloaterDef *ss_floater_def(const ssFloater *f) { return f ? &f->def : NULL; }
double ss_floater_volume(const ssFloater *f) { return f ? f->volume : 0.0; }

void ss_floater_solid(const ssFloater *f, double centroid[3], double inertia[3][3])
{
    if (!f) return;
    if (centroid) memcpy(centroid, f->centroid_b, sizeof f->centroid_b);
    if (inertia) memcpy(inertia, f->inertia_b, sizeof f->inertia_b);
}

void ss_floater_projected_areas(const ssFloater *f, double area[3])
{
    if (f && area) memcpy(area, f->area, sizeof f->area);
}

/* Submerged volume and centroid (body axes); waterplane area to *wpa when not NULL. */
static double submerged(const ssFloater *f, const double p[3], const double R[3][3], double cb[3],
                        double *wpa)
{
    const double nb[3] = {R[2][0], R[2][1], R[2][2]}; /* down in body axes */
    double n[3];
    ss_m3_tmulv(SS_CM3(f->def.rotation), nb, n);       /* down in shape (= tank) axes */
    const double zero[3] = {0, 0, 0};
    double o_b[3];
    tank_to_body(f, zero, o_b);                        /* tank origin, body axes */
    const double level = f->def.sea_z - (p[2] + ss_v3_dot(nb, o_b));
    double s = 0.0;
    for (int i = 0; i < 3; i++) s += fabs(n[i]) * f->half[i];
    if (wpa) *wpa = 0.0;
    if (level >= s) {
        if (cb) memcpy(cb, f->centroid_b, sizeof f->centroid_b);
        return 0.0;
    }
    if (level <= -s) {
        if (cb) memcpy(cb, f->centroid_b, sizeof f->centroid_b);
        return f->volume;
    }
    ssWaterProps w;
    if (ss_tank_moments_below(f->tank, n, level, &w, NULL) != SS_OK || !(w.volume > 0.0)) {
        if (cb) memcpy(cb, f->centroid_b, sizeof f->centroid_b);
        return 0.0;
    }
    if (cb) tank_to_body(f, w.com, cb);
    if (wpa) *wpa = w.free_surface_area;
    return w.volume > f->volume ? f->volume : w.volume;
}

double ss_floater_submerged(const ssFloater *f, const double p[3], const double R[3][3], double cb[3])
{
    if (!f || !p || !R) return 0.0;
    return submerged(f, p, R, cb, NULL);
}

ssStatus ss_floater_loads(const ssFloater *f, const ssFloaterPose *pose, ssFloaterLoads *out, ssError *err)
{
    if (!f || !pose || !out)
        return ss_error_set(err, SS_ERR_INVALID, "pose", "%s is NULL", !f ? "floater" : !pose ? "pose" : "out");
    for (int i = 0; i < 3; i++) {
        int ok = isfinite(pose->position[i]) && isfinite(pose->velocity[i]) && isfinite(pose->omega[i]);
        for (int j = 0; j < 3; j++) ok = ok && isfinite(pose->R[i][j]);
        if (!ok)
            return ss_error_set(err, SS_ERR_INVALID, "pose",
                                "the floater's pose has a non-finite component (row %d: position "
                                "%g, velocity %g, omega %g)", i, pose->position[i], pose->velocity[i],
                                pose->omega[i]);
    }
    memset(out, 0, sizeof *out);
    const ssFloaterDef *d = &f->def;
    const double V = submerged(f, pose->position, pose->R, out->cb, &out->waterplane_area);
    double rc[3]; /* centroid relative to the origin, NED axes */
    ss_m3_mulv(pose->R, out->cb, rc);
    for (int i = 0; i < 3; i++) out->cb_world[i] = pose->position[i] + rc[i];
    out->volume = V;
    out->fraction = f->volume > 0.0 ? fmin(1.0, V / f->volume) : 0.0;
    if (!(V > 0.0)) return SS_OK;
    const double rho = d->water_density;
    out->buoyancy[2] = -rho * d->gravity * V;
    /* drag at the submerged centroid */
    double wxr[3], vc[3];
    ss_v3_cross(pose->omega, rc, wxr);
    for (int i = 0; i < 3; i++) vc[i] = pose->velocity[i] + wxr[i] - d->current[i];
    const double speed = ss_v3_norm(vc);
    double area = 0.0;
    if (speed > 0.0) {
        double db[3], ds[3], dn[3] = {vc[0] / speed, vc[1] / speed, vc[2] / speed};
        ss_m3_tmulv(pose->R, dn, db);
        ss_m3_tmulv(SS_CM3(d->rotation), db, ds);
        for (int i = 0; i < 3; i++) area += fabs(ds[i]) * f->area[i];
    }
    const double kq = 0.5 * rho * d->drag_cd * area * out->fraction * speed;
    const double kl = d->linear_damping * rho * V;
    for (int i = 0; i < 3; i++) {
        out->drag[i] = -(kq + kl) * vc[i];
        out->drag_moment[i] = -d->angular_damping * rho * V * f->L2 * pose->omega[i];
    }
    double fsum[3], m[3];
    for (int i = 0; i < 3; i++) fsum[i] = out->buoyancy[i] + out->drag[i];
    ss_v3_cross(rc, fsum, m);
    for (int i = 0; i < 3; i++) {
        out->force[i] = fsum[i];
        out->moment[i] = m[i] + out->drag_moment[i];
    }
    return SS_OK;
}
