/* The scene plan (scene_plan.h): a scenario's scene bodies in an engine's world, once. */
#include "scene_plan.h"

#include <math.h>
#include <string.h>

/* the scenario's tuning of a floater of `grid` cells per axis */
static ssFloaterDef floater_def(const ssScenario *sc, int grid)
{
    ssFloaterDef d = ss_default_floater_def();
    d.grid[0] = d.grid[1] = d.grid[2] = grid;
    d.water_density = sc->env.water_density;
    d.gravity = sc->env.gravity;
    d.sea_z = sc->env.sea_level_z;
    memcpy(d.current, sc->env.current, sizeof d.current);
    return d;
}

void run_plan_tune(ssFloaterDef *d, const ssFloaterDef *from)
{
    memcpy(d->grid, from->grid, sizeof d->grid);
    d->water_density = from->water_density;
    d->gravity = from->gravity;
    d->sea_z = from->sea_z;
    memcpy(d->current, from->current, sizeof d->current);
    d->drag_cd = from->drag_cd;
    d->linear_damping = from->linear_damping;
    d->angular_damping = from->angular_damping;
}

static void plan_floe(RunPlanFloe *f, const ssScenario *sc, const ssFrameMap *map, const double *offset_ned, int i)
{
    const ssFloesDef *fd = &sc->scene.floes;
    double c[3];
    for (int k = 0; k < 3; k++) c[k] = fd->first[k] + i * fd->spacing[k];
    if (offset_ned)
        for (int k = 0; k < 3; k++) c[k] += offset_ned[k];
    /* afloat: the draft of a floe of its density, level */
    if (fd->afloat) c[2] = sc->env.sea_level_z + (fd->density / sc->env.water_density - 0.5) * fd->size[2];
    ss_frame_pos_from_ned(map, c, f->center);
    for (int j = 0; j < 3; j++) { /* level floe: body axes = world axes; NED edges -> engine axes */
        f->L[j] = 0.0;
        for (int k = 0; k < 3; k++) f->L[j] += fabs(map->C[k][j]) * fd->size[k];
        f->half[j] = 0.5 * f->L[j];
    }
    f->mass = fd->density * fd->size[0] * fd->size[1] * fd->size[2];
    f->def = floater_def(sc, fd->grid);
    for (int k = 0; k < 3; k++) f->def.size[k] = f->L[k];
    f->def.drag_cd = fd->drag_cd;
    f->def.linear_damping = fd->linear_damping;
    f->def.angular_damping = fd->angular_damping;
}

void run_scene_plan(RunScenePlan *p, const ssScenario *sc, const ssFrameMap *map, const double *offset_ned)
{
    memset(p, 0, sizeof *p);
    p->map = *map;
    p->g = sc->env.gravity;
    p->sea_z = sc->env.sea_level_z;
    const double down_ned[3] = {0, 0, -1};
    ss_frame_vec_from_ned(map, down_ned, p->up);
    for (int k = 0; k < 3; k++) p->gvec[k] = -p->g * p->up[k];
    p->n_floes = sc->scene.floes.count;
    for (int i = 0; i < p->n_floes; i++) plan_floe(&p->floe[i], sc, map, offset_ned, i);
    const ssBuoyDef *bd = &sc->scene.buoy;
    RunPlanBuoy *b = &p->buoy;
    b->enabled = bd->enabled;
    if (!bd->enabled) return;
    b->mass = bd->mass;
    b->radius = bd->radius;
    memcpy(b->hull_point, bd->hull_point, sizeof b->hull_point);
    ss_frame_vec_from_ned(map, bd->hull_point, b->hull_point_e);
    for (int k = 0; k < 3; k++) b->tether[k] = bd->tether_length * p->up[k];
    b->def = floater_def(sc, bd->grid);
    b->def.shape = SS_FLOATER_SPHERE;
    b->def.radius = bd->radius;
}
