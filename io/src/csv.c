/* The CSV tables of a run (subsim_io/results.h): trajectory.csv, tanks.csv, contact.csv. */
#include "subsim_io/results.h"

#include <math.h>
#include <stdio.h>

#define RAD2DEG (180.0 / 3.14159265358979323846)

void ss_write_trajectory_header(FILE *f)
{
    fputs("t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg,u_mps,v_mps,w_mps,p_degps,q_degps,r_degps,"
          "mass_kg,xg_m,yg_m,zg_m,ixx_kgm2,iyy_kgm2,izz_kgm2,"
          "ixy_kgm2,ixz_kgm2,iyz_kgm2,buoyancy_n,weight_n,submerged_fraction,xb_m,yb_m,zb_m,thrust_n\n", f);
}

void ss_write_trajectory_row(FILE *f, double t, const double *x, const ssLoads *L)
{
    double rpy[3];
    ss_quat_to_euler(x + 3, rpy);
    const ssMassProps *m = &L->mass;
    fprintf(f, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
               "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
            t, x[0], x[1], x[2], rpy[0] * RAD2DEG, rpy[1] * RAD2DEG, rpy[2] * RAD2DEG, x[7], x[8], x[9],
            x[10] * RAD2DEG, x[11] * RAD2DEG, x[12] * RAD2DEG, m->mass, m->com[0], m->com[1], m->com[2],
            m->inertia[0][0], m->inertia[1][1], m->inertia[2][2], m->inertia[0][1], m->inertia[0][2],
            m->inertia[1][2], L->buoyancy, L->weight, L->sub.fraction, L->sub.cb[0], L->sub.cb[1],
            L->sub.cb[2], L->thrust);
}

void ss_write_tanks_header(FILE *f)
{
    fputs("t_s,tank,name,mass_kg,xg_m,yg_m,zg_m,ixx_kgm2,iyy_kgm2,izz_kgm2,ixy_kgm2,ixz_kgm2,iyz_kgm2,"
          "rate_kgps,level_m,free_surface_m2\n", f);
}

void ss_write_tanks_rows(FILE *f, double t, const ssScenario *sc, const ssLoads *L)
{
    for (int k = 0; k < sc->boat.n_tanks; k++) {
        const ssMassProps *w = &L->water[k];
        fprintf(f, "%.6f,%d,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", t, k,
                sc->boat.tanks[k].name, w->mass, w->com[0], w->com[1], w->com[2], w->inertia[0][0],
                w->inertia[1][1], w->inertia[2][2], w->inertia[0][1], w->inertia[0][2], w->inertia[1][2],
                L->water_rate[k], L->water_tank[k].level, L->water_tank[k].free_surface_area);
    }
}

void ss_write_contact_header(FILE *f)
{
    fputs("t_s,contact_force_n,penetration_m,points,net_buoyancy_n\n", f);
}

void ss_write_contact_row(FILE *f, double t, double force_n, double penetration_m, int points, const ssLoads *L)
{
    fprintf(f, "%.6f,%.9g,%.9g,%d,%.9g\n", t, force_n, penetration_m, points, L->buoyancy - L->weight);
}
