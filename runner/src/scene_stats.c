/* The scene bodies' bookkeeping both backends share (scene_stats.h). */
#include "scene_stats.h"

#include <math.h>
#include <string.h>

#include "obstacles.h"

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* kinetic energy of a body with principal moments I about its own axes, from its NED pose */
static double kinetic(const ssFloaterPose *ps, double m, const double I[3])
{
    double wb[3];
    for (int i = 0; i < 3; i++) wb[i] = ps->R[0][i] * ps->omega[0] + ps->R[1][i] * ps->omega[1] + ps->R[2][i] * ps->omega[2];
    return 0.5 * m * dot3(ps->velocity, ps->velocity) + 0.5 * (I[0] * wb[0] * wb[0] + I[1] * wb[1] * wb[1] + I[2] * wb[2] * wb[2]);
}

void run_floe_start(RunFloe *f, const ssFloaterPose *ps, double g)
{
    f->Ub = 0.0;
    f->E0 = kinetic(ps, f->mass, f->I) - f->mass * g * ps->position[2];
    memcpy(f->start, ps->position, sizeof f->start);
    f->st.finite = 1;
}

void run_floe_lost(RunFloe *f) { f->st.finite = 0; }

double run_floe_after_step(RunFloe *f, const ssFloaterPose *ps, const ssFloaterLoads *L, double g, double sea_z, double dt)
{
    const double r[3] = {L->cb_world[0] - ps->position[0], L->cb_world[1] - ps->position[1], L->cb_world[2] - ps->position[2]};
    const double Mb[3] = {r[1] * L->buoyancy[2] - r[2] * L->buoyancy[1], r[2] * L->buoyancy[0] - r[0] * L->buoyancy[2],
                          r[0] * L->buoyancy[1] - r[1] * L->buoyancy[0]};
    f->Ub -= dt * (dot3(L->buoyancy, ps->velocity) + dot3(Mb, ps->omega));
    const double ke = kinetic(ps, f->mass, f->I);
    const double E = ke - f->mass * g * ps->position[2] + f->Ub;
    ssFloeStats *st = &f->st;
    st->max_speed = fmax(st->max_speed, sqrt(dot3(ps->velocity, ps->velocity)));
    st->max_kinetic_energy = fmax(st->max_kinetic_energy, ke);
    st->final_kinetic_energy = ke;
    st->max_energy = fmax(st->max_energy, E - f->E0);
    double lowest = ps->position[2];
    for (int j = 0; j < 3; j++) lowest += 0.5 * fabs(ps->R[2][j]) * f->L[j];
    st->final_draft = lowest - sea_z;
    st->final_fraction = L->fraction;
    memcpy(st->final_position, ps->position, sizeof ps->position);
    st->displacement = hypot(ps->position[0] - f->start[0], ps->position[1] - f->start[1]);
    if (!isfinite(E)) st->finite = 0;
    return E - f->E0;
}

void run_buoy_after_step(ssSceneStats *st, const ssFloaterPose *ps, double sea_z)
{
    st->buoy_final_depth = ps->position[2] - sea_z;
    st->buoy_max_speed = fmax(st->buoy_max_speed, sqrt(dot3(ps->velocity, ps->velocity)));
}

void run_scene_energy(ssSceneStats *st, double gain, const double *hull_work)
{
    st->floes_energy_gain_max = fmax(st->floes_energy_gain_max, gain);
    if (!hull_work) {
        st->energy_excess_max = NAN;
        return;
    }
    st->energy_excess_max = fmax(st->energy_excess_max, gain - *hull_work);
    st->hull_work = *hull_work;
}

void run_hull_speed(ssSceneStats *st, const double v[3])
{
    st->hull_max_speed = fmax(st->hull_max_speed, sqrt(dot3(v, v)));
}

void run_buoy_anchor(ssSceneStats *st, const double a[3], const double hp[3])
{
    const double d[3] = {a[0] - hp[0], a[1] - hp[1], a[2] - hp[2]};
    st->buoy_anchor_error_max = fmax(st->buoy_anchor_error_max, sqrt(dot3(d, d)));
}

void run_buoy_joint(ssSceneStats *st, const double a1[3], const double a2[3], const double F[3])
{
    const double d[3] = {a1[0] - a2[0], a1[1] - a2[1], a1[2] - a2[2]};
    st->buoy_joint_error_max = fmax(st->buoy_joint_error_max, sqrt(dot3(d, d)));
    st->buoy_tension_max = fmax(st->buoy_tension_max, sqrt(dot3(F, F)));
}

int run_scene_bodies(RunFloaterPose pose, const void *const *floes, int n, const void *buoy, ssBodyPose *out, int max)
{
    int k = 0;
    ssFloaterPose ps;
    for (int i = 0; i < n; i++, k++)
        if (k < max && pose(floes[i], &ps) == SS_OK) run_body_pose(&ps, SS_BODY_FLOE, i, &out[k]);
    if (buoy) {
        if (k < max && pose(buoy, &ps) == SS_OK) run_body_pose(&ps, SS_BODY_BUOY, 0, &out[k]);
        k++;
    }
    return k;
}
