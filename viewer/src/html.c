/* view.html: the page template with three.js, OrbitControls and the runs' data inlined. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "subsim_viewer/viewer.h"
#include "view_internal.h"

int ss_view_available(void) { return vw_have_three; }

json_t *vw_load_json(const char *path, char *msg, size_t mn)
{
    json_error_t je;
    json_t *o = json_load_file(path, 0, &je);
    if (!o && je.line > 0) snprintf(msg, mn, "%s:%d: %s", path, je.line, je.text);
    else if (!o) snprintf(msg, mn, "%s", je.text);
    else if (!json_is_object(o)) {
        snprintf(msg, mn, "%s: not a JSON object", path);
        json_decref(o);
        o = NULL;
    }
    return o;
}

int vw_write_atomic(const char *path, const void *const *parts, const size_t *sizes, int nparts, char *msg, size_t mn)
{
    char tmp[1300];
    snprintf(tmp, sizeof tmp, "%s.tmp-%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "wb");
    if (!f) {
        snprintf(msg, mn, "cannot write %s: %s", tmp, strerror(errno));
        return 1;
    }
    int ok = 1;
    for (int i = 0; i < nparts; i++) ok = ok && fwrite(parts[i], 1, sizes[i], f) == sizes[i];
    ok = (fclose(f) == 0) && ok;
    if (!ok || rename(tmp, path) != 0) {
        snprintf(msg, mn, "cannot write %s: %s", path, strerror(errno));
        remove(tmp);
        return 1;
    }
    return 0;
}

/* A number, or null for a non-finite one (JSON has no NaN; the arrays keep their length). */
static json_t *jnum(double v) { return isfinite(v) ? json_real(v) : json_null(); }

static json_t *darr(const double *v, long n, long stride)
{
    json_t *a = json_array();
    for (long i = 0; i < n; i++) json_array_append_new(a, jnum(v[i * stride]));
    return a;
}

static json_t *mesh_json(const VwMesh *m)
{
    json_t *o = json_object();
    json_object_set_new(o, "name", json_string(m->name));
    json_t *p = json_array(), *ix = json_array();
    for (int i = 0; i < 3 * m->nv; i++) json_array_append_new(p, json_real((double)m->pos[i]));
    for (int i = 0; i < m->ni; i++) json_array_append_new(ix, json_integer(m->idx[i]));
    json_object_set_new(o, "pos", p);
    json_object_set_new(o, "idx", ix);
    return o;
}

static json_t *meshes_json(const VwMeshes *m)
{
    json_t *o = json_object(), *h = json_array(), *t = json_array(), *b = json_array();
    for (int i = 0; i < m->n_hull; i++) json_array_append_new(h, mesh_json(&m->hull[i]));
    for (int i = 0; i < m->n_tanks; i++) json_array_append_new(t, mesh_json(&m->tank[i]));
    for (int i = 0; i < m->n_bodies; i++) json_array_append_new(b, mesh_json(&m->body[i]));
    json_object_set_new(o, "hull", h);
    json_object_set_new(o, "tanks", t);
    json_object_set_new(o, "bodies", b);
    return o;
}

static json_t *run_json(const VwRun *r, const char *label)
{
    json_t *o = json_object();
    json_object_set_new(o, "label", json_string(label));
    const char *k[] = {"t", "x", "y", "z", "roll", "pitch", "yaw", "u", "v", "w"};
    const double *v[] = {r->t, r->x, r->y, r->z, r->roll, r->pitch, r->yaw, r->u, r->v, r->w};
    for (int i = 0; i < 10; i++) json_object_set_new(o, k[i], darr(v[i], r->n, 1));
    json_t *tk = json_array();
    for (int j = 0; r->tank_mass && j < r->n_tanks; j++) {
        json_t *x = json_object();
        json_object_set_new(x, "name", json_string(r->tank_name[j]));
        json_object_set_new(x, "mass", darr(r->tank_mass + j, r->n, r->n_tanks));
        json_object_set_new(x, "level", darr(r->tank_level + j, r->n, r->n_tanks));
        json_array_append_new(tk, x);
    }
    json_object_set_new(o, "tanks", tk);
    json_t *bd = json_array();
    for (int j = 0; r->body_pose && j < r->n_bodies; j++) {
        json_t *x = json_object(), *p = json_array();
        json_object_set_new(x, "name", json_string(r->body_name[j]));
        for (long i = 0; i < r->n; i++)
            for (int q = 0; q < 7; q++) json_array_append_new(p, jnum(r->body_pose[(i * r->n_bodies + j) * 7 + q]));
        json_object_set_new(x, "pose", p);
        json_array_append_new(bd, x);
    }
    json_object_set_new(o, "bodies", bd);
    json_t *cs = json_array(), *cp = json_array();
    for (long i = 0; i < r->n_contacts; i++) {
        json_array_append_new(cs, json_integer(r->contact_sample[i]));
        for (int q = 0; q < 6; q++) json_array_append_new(cp, jnum(r->contact[i * 6 + q]));
    }
    json_object_set_new(o, "contact_sample", cs);
    json_object_set_new(o, "contact_pf", cp);
    return o;
}

/* The last path component of dir (without trailing slashes). */
static void base_name(const char *dir, char *out, size_t n)
{
    size_t l = strlen(dir);
    while (l > 1 && dir[l - 1] == '/') l--;
    size_t s = l;
    while (s > 0 && dir[s - 1] != '/') s--;
    snprintf(out, n, "%.*s", (int)(l - s), dir + s);
}

/* Splits the template at its three markers. */
static int split_template(const char *tpl, const char *part[4], size_t len[4])
{
    static const char *mk[3] = {"/*@THREE@*/", "/*@ORBIT@*/", "/*@DATA@*/"};
    const char *p = tpl;
    for (int i = 0; i < 3; i++) {
        const char *q = strstr(p, mk[i]);
        if (!q) return -1;
        part[i] = p;
        len[i] = (size_t)(q - p);
        p = q + strlen(mk[i]);
    }
    part[3] = p;
    len[3] = strlen(p);
    return 0;
}

ssStatus vw_status(int rc, const char *msg, ssError *err)
{
    if (rc == 0) return SS_OK;
    return ss_error_set(err, rc == 2 ? SS_ERR_INVALID : SS_ERR_IO, "view", "%s", msg);
}

static int write_html(const ssViewRun *runs, int n, const char *scene_json, const char *out_path, char *msg, size_t mn)
{
    if (n < 1 || n > 16) {
        snprintf(msg, mn, "%d runs: a page shows 1 to 16", n);
        return 2;
    }
    char sp[1200];
    if (scene_json) snprintf(sp, sizeof sp, "%s", scene_json);
    else snprintf(sp, sizeof sp, "%s/scene.json", runs[0].dir);
    json_t *scene = vw_load_json(sp, msg, mn);
    if (!scene) return 2;
    VwMeshes m;
    int rc = vw_meshes_build(scene, &m, msg, mn);
    if (rc != 0) {
        json_decref(scene);
        return rc;
    }
    json_t *root = json_object(), *ra = json_array();
    json_object_set_new(root, "format", json_string("subsim-view/1"));
    json_object_set_new(root, "scene", scene);
    json_object_set_new(root, "meshes", meshes_json(&m));
    vw_meshes_free(&m);
    for (int i = 0; rc == 0 && i < n; i++) {
        VwRun r;
        rc = vw_run_load(&r, runs[i].dir, runs[i].trajectory, msg, mn);
        if (rc != 0) break;
        char lab[256];
        if (runs[i].label) snprintf(lab, sizeof lab, "%s", runs[i].label);
        else base_name(runs[i].dir, lab, sizeof lab);
        json_array_append_new(ra, run_json(&r, lab));
        vw_run_free(&r);
    }
    json_object_set_new(root, "runs", ra);
    char *data = rc == 0 ? json_dumps(root, JSON_COMPACT | JSON_REAL_PRECISION(7) | JSON_ESCAPE_SLASH) : NULL;
    json_decref(root);
    if (rc != 0) return rc;
    if (!data) {
        snprintf(msg, mn, "out of memory encoding the page data");
        return 1;
    }
    const char *tp[4];
    size_t tl[4];
    if (split_template((const char *)vw_template_html, tp, tl) != 0) {
        free(data);
        snprintf(msg, mn, "internal: the page template lacks its markers");
        return 1;
    }
    const void *parts[7] = {tp[0], vw_three_js, tp[1], vw_orbit_js, tp[2], data, tp[3]};
    size_t sizes[7] = {tl[0], vw_three_js_size, tl[1], vw_orbit_js_size, tl[2], strlen(data), tl[3]};
    rc = vw_write_atomic(out_path, parts, sizes, 7, msg, mn);
    free(data);
    return rc;
}

ssStatus ss_view_write_html(const ssViewRun *runs, int n, const char *scene_json, const char *out_path, ssError *err)
{
    if (!vw_have_three)
        return ss_error_set(err, SS_ERR_UNSUPPORTED, "view",
                            "this subsim was built without three.js (install Debian's libjs-three, "
                            "/usr/share/javascript/three/three.min.js, and rebuild): cannot write %s", out_path);
    char msg[1400] = "";
    return vw_status(write_html(runs, n, scene_json, out_path, msg, sizeof msg), msg, err);
}
