/* scene.json: the scenario's geometry as the model has it (viewer.h). */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "subsim/hull.h"
#include "subsim_viewer/viewer.h"
#include "view_internal.h"

#define RAD2DEG (180.0 / 3.14159265358979323846)
#define VW_STATIONS 97 /* profile stations: cosine-spaced, dense at the bow and the tail tip */

static json_t *vec(const double *v, int n)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++) json_array_append_new(a, json_real(v[i]));
    return a;
}

static json_t *fin_json(const ssFinDef *f)
{
    json_t *o = json_object();
    json_object_set_new(o, "root_m", vec(f->root, 3));
    json_object_set_new(o, "span_m", json_real(f->span));
    json_object_set_new(o, "chord_m", json_real(f->chord));
    json_object_set_new(o, "thickness_m", json_real(f->thickness));
    json_object_set_new(o, "dihedral_deg", json_real(f->dihedral * RAD2DEG));
    return o;
}

static json_t *hull_json(const ssHullDef *h)
{
    json_t *o = json_object();
    json_object_set_new(o, "length_m", json_real(h->length));
    json_object_set_new(o, "diameter_m", json_real(h->diameter));
    json_object_set_new(o, "nose_length_m", json_real(h->nose_length));
    json_object_set_new(o, "tail_length_m", json_real(h->tail_length));
    json_object_set_new(o, "tail_exponent", json_real(h->tail_exponent));
    /* the body of revolution: [x, r] from the tail tip to the nose tip (ss_hull_radius) */
    json_t *st = json_array();
    for (int i = 0; i < VW_STATIONS; i++) {
        double x = -0.5 * h->length * cos(3.14159265358979323846 * i / (VW_STATIONS - 1));
        if (i == 0) x = -0.5 * h->length;
        if (i == VW_STATIONS - 1) x = 0.5 * h->length;
        double xr[2] = {x, ss_hull_radius(h, x)};
        json_array_append_new(st, vec(xr, 2));
    }
    json_object_set_new(o, "stations", st);
    if (h->casing_length > 0.0) {
        json_t *c = json_object();
        json_object_set_new(c, "x_m", json_real(h->casing_x));
        json_object_set_new(c, "length_m", json_real(h->casing_length));
        json_object_set_new(c, "width_m", json_real(h->casing_width));
        json_object_set_new(c, "top_m", json_real(h->casing_top));
        json_object_set_new(o, "casing", c);
    }
    if (h->sail.span > 0.0 && h->sail.chord > 0.0) json_object_set_new(o, "sail", fin_json(&h->sail));
    json_t *fins = json_array();
    for (int i = 0; i < h->n_stern_fins; i++) json_array_append_new(fins, fin_json(&h->stern_fins[i]));
    json_object_set_new(o, "stern_planes", fins);
    return o;
}

static json_t *tank_json(const ssTankPlacement *tp, double rho)
{
    json_t *o = json_object();
    const ssShape *s = &tp->tank.shape;
    json_object_set_new(o, "name", json_string(tp->name));
    if (s->type == SS_SHAPE_BOX) {
        json_object_set_new(o, "shape", json_string("box"));
        json_object_set_new(o, "size_m", vec(s->size, 3));
    } else if (s->type == SS_SHAPE_CYLINDER) {
        static const char *ax[3] = {"x", "y", "z"};
        json_object_set_new(o, "shape", json_string("cylinder"));
        json_object_set_new(o, "radius_m", json_real(s->radius));
        json_object_set_new(o, "length_m", json_real(s->length));
        json_object_set_new(o, "axis", json_string(ax[s->axis >= 0 && s->axis < 3 ? s->axis : 0]));
    } else {
        json_object_set_new(o, "shape", json_string("custom"));
    }
    json_object_set_new(o, "position_m", vec(tp->position, 3));
    double rpy[3] = {tp->rpy[0] * RAD2DEG, tp->rpy[1] * RAD2DEG, tp->rpy[2] * RAD2DEG};
    json_object_set_new(o, "attitude_deg", vec(rpy, 3));
    json_object_set_new(o, "capacity_kg", json_real(ss_shape_volume(s) * rho));
    json_object_set_new(o, "initial_fill", json_real(tp->initial_fill));
    return o;
}

static json_t *bodies_json(const ssScenario *sc)
{
    json_t *a = json_array();
    const ssFloesDef *fd = &sc->scene.floes;
    for (int i = 0; i < fd->count; i++) {
        json_t *o = json_object();
        char name[32];
        snprintf(name, sizeof name, "floe%d", i);
        double c[3];
        for (int k = 0; k < 3; k++) c[k] = fd->first[k] + i * fd->spacing[k];
        if (fd->afloat) c[2] = sc->env.sea_level_z + (fd->density / sc->env.water_density - 0.5) * fd->size[2];
        json_object_set_new(o, "name", json_string(name));
        json_object_set_new(o, "kind", json_string("floe"));
        json_object_set_new(o, "shape", json_string("box"));
        json_object_set_new(o, "size_m", vec(fd->size, 3));
        json_object_set_new(o, "position_m", vec(c, 3));
        json_array_append_new(a, o);
    }
    const ssBuoyDef *b = &sc->scene.buoy;
    if (b->enabled) {
        json_t *o = json_object();
        json_object_set_new(o, "name", json_string("buoy"));
        json_object_set_new(o, "kind", json_string("buoy"));
        json_object_set_new(o, "shape", json_string("sphere"));
        json_object_set_new(o, "radius_m", json_real(b->radius));
        json_object_set_new(o, "hull_point_m", vec(b->hull_point, 3));
        json_object_set_new(o, "tether_length_m", json_real(b->tether_length));
        /* the start: the centre tether_length above the hull point (initial attitude level) */
        double c[3] = {sc->init.position[0] + b->hull_point[0], sc->init.position[1] + b->hull_point[1],
                       sc->init.position[2] + b->hull_point[2] - b->tether_length};
        json_object_set_new(o, "position_m", vec(c, 3));
        json_array_append_new(a, o);
    }
    return a;
}

json_t *vw_scene_json(const ssScenario *sc)
{
    json_t *o = json_object();
    json_object_set_new(o, "format", json_string("subsim-scene/1"));
    json_object_set_new(o, "frames", json_string("NED world (z down), FRD body; m, deg"));
    json_object_set_new(o, "scenario", json_string(sc->name));
    json_object_set_new(o, "hull", hull_json(&sc->boat.hull));
    json_t *tk = json_array();
    for (int k = 0; k < sc->boat.n_tanks; k++)
        json_array_append_new(tk, tank_json(&sc->boat.tanks[k], sc->env.water_density));
    json_object_set_new(o, "tanks", tk);
    json_t *sea = json_object();
    json_object_set_new(sea, "z_m", json_real(sc->env.sea_level_z));
    json_object_set_new(o, "sea", sea);
    if (sc->obstacles.ice.enabled) {
        const ssIceDef *i = &sc->obstacles.ice;
        json_t *c = json_object();
        json_object_set_new(c, "underside_z_m", json_real(sc->env.sea_level_z + i->underside_depth));
        json_object_set_new(c, "thickness_m", json_real(i->thickness));
        double xr[2] = {i->x_min, i->x_max}, yr[2] = {i->y_min, i->y_max};
        json_object_set_new(c, "x_range_m", vec(xr, 2));
        json_object_set_new(c, "y_range_m", vec(yr, 2));
        json_object_set_new(o, "ice", c);
    }
    if (sc->obstacles.seabed.enabled) {
        json_t *c = json_object();
        json_object_set_new(c, "z_m", json_real(sc->env.sea_level_z + sc->obstacles.seabed.depth));
        json_object_set_new(o, "seabed", c);
    }
    json_object_set_new(o, "bodies", bodies_json(sc));
    double p0[3] = {sc->init.position[0], sc->init.position[1], sc->init.position[2]};
    json_object_set_new(o, "initial_position_m", vec(p0, 3));
    return o;
}

ssStatus ss_view_write_scene(const ssScenario *sc, const char *path, ssError *err)
{
    json_t *o = vw_scene_json(sc);
    int rc = json_dump_file(o, path, JSON_INDENT(1) | JSON_REAL_PRECISION(10) | JSON_PRESERVE_ORDER);
    json_decref(o);
    if (rc != 0) return ss_error_set(err, SS_ERR_IO, "view", "cannot write %s", path);
    return SS_OK;
}

void ss_view_bodies_header(FILE *f) { fputs("t_s,body,name,x_m,y_m,z_m,qw,qx,qy,qz\n", f); }

void ss_view_bodies_rows(FILE *f, double t, int n, const char *const *names, const double (*p)[7])
{
    for (int i = 0; i < n; i++)
        fprintf(f, "%.6f,%d,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", t, i, names[i], p[i][0], p[i][1], p[i][2],
                p[i][3], p[i][4], p[i][5], p[i][6]);
}

void ss_view_contacts_header(FILE *f) { fputs("t_s,x_m,y_m,z_m,fx_n,fy_n,fz_n\n", f); }

void ss_view_contacts_rows(FILE *f, double t, int n, const double (*p)[6])
{
    for (int i = 0; i < n; i++)
        fprintf(f, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", t, p[i][0], p[i][1], p[i][2], p[i][3], p[i][4], p[i][5]);
}
