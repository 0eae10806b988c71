/* subsim tank: water mass properties of one tank (cells, exact or sort method). */
#define _POSIX_C_SOURCE 200809L
#include "cli_cmds.h"
#include "cli_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "subsim/tank.h"

static const char *TANK_HELP =
    "usage: subsim tank --shape box --size LX,LY,LZ\n"
    "                 | --shape cylinder --radius R --length L --axis x|y|z\n"
    "                   (--water-kg M | --fill F | --remove-kg M)\n"
    "                   [--attitude ROLL,PITCH,YAW] [--grid NX,NY,NZ] [--density RHO]\n"
    "                   [--method cells|exact|sort] [--json]\n"
    "\n"
    "Mass, centre of mass and full inertia tensor of the water in one ballast tank, with the\n"
    "free surface level in the world (quasi-static water, as in the seed paper).\n"
    "\n"
    "  --shape box|cylinder   tank shape, centred on its geometric centre, tank axes FRD\n"
    "  --size LX,LY,LZ        box edge lengths, m\n"
    "  --radius R --length L  cylinder radius and length, m\n"
    "  --axis x|y|z           cylinder axis in tank axes\n"
    "  --water-kg M           water mass in the tank, kg (0 .. full)\n"
    "  --fill F               water volume as a fraction of the tank volume (0 .. 1)\n"
    "  --remove-kg M          water removed from a full tank, kg\n"
    "                         (exactly one of --water-kg, --fill, --remove-kg)\n"
    "  --attitude R,P,Y       tank axes relative to the level world, degrees, ZYX order\n"
    "                         (default 0,0,0: upright)\n"
    "  --grid NX,NY,NZ        volume cells over the bounding box (default 50,100,100, the paper's)\n"
    "  --density RHO          water density, kg/m^3 (default 1000, the paper's validation value)\n"
    "  --method M             cells: fast column evaluator (default); exact: closed-form/\n"
    "                         quadrature evaluator, no grid; sort: the paper's rotate-and-sort\n"
    "                         reference (slow, O(N log N))\n"
    "  --json                 print one JSON object instead of a table\n"
    "\n"
    "Output: mass_kg, volume_m3, cells (grid cells inside the shape), grid, com_tank_m (tank\n"
    "axes), com_world_m (world-aligned NED axes through the tank centre), inertia_com_tank_kgm2\n"
    "and inertia_com_world_kgm2 (3x3, about the centre of mass; off-diagonals are tensor\n"
    "elements -integral(x y dm)), free_surface_area_m2, level_m, capacity_m3, fill.\n"
    "Exit codes: 0 success, 2 bad input or usage, 1 other failure.\n";

int cmd_tank(int argc, char **argv)
{
    const char *cmd = "tank";
    TankArgs a;
    char pmsg[1024];
    int prc = cli_parse_tank(argc, argv, &a, pmsg, sizeof pmsg);
    if (prc != CLI_OK) {
        fprintf(stderr, "%s\n", pmsg);
        return prc;
    }
    if (a.help) {
        fputs(TANK_HELP, stdout);
        return CLI_OK;
    }
    const char *shape_name = a.shape_name, *method = a.method;
    const ssShape shape = a.shape;
    ssTankDef def = a.def;
    const double density = a.density, cap = a.capacity, volume = a.volume;
    const double *att_deg = a.att_deg;
    const int json = a.json;
    ssError err = {0};

    const double deg = acos(-1.0) / 180.0;
    double R[3][3], down[3];
    ss_rotation_from_euler(att_deg[0] * deg, att_deg[1] * deg, att_deg[2] * deg, R);
    ss_down_from_euler(att_deg[0] * deg, att_deg[1] * deg, att_deg[2] * deg, down);

    ssWaterProps w;
    long cells = -1;
    if (strcmp(method, "exact") == 0) {
        if (ss_exact_evaluate(&shape, density, volume, down, &w, &err) != SS_OK)
            return err.status == SS_ERR_INVALID ? cli_usage_error(cmd, "%s", err.message)
                                                : cli_failure(cmd, "%s", err.message);
    } else {
        def.shape = shape;
        def.density = density;
        def.with_sort_reference = strcmp(method, "sort") == 0;
        ssTank *tank = ss_tank_create(&def, &err);
        if (!tank)
            return err.status == SS_ERR_INVALID || err.status == SS_ERR_NOMEM
                       ? cli_usage_error(cmd, "%s", err.message)
                       : cli_failure(cmd, "%s", err.message);
        cells = ss_tank_cell_count(tank);
        ssStatus st = def.with_sort_reference ? ss_tank_evaluate_sort(tank, volume, down, &w, &err)
                                              : ss_tank_evaluate(tank, NULL, volume, down, &w, &err);
        ss_tank_destroy(tank);
        if (st != SS_OK)
            return st == SS_ERR_INVALID ? cli_usage_error(cmd, "%s", err.message)
                                        : cli_failure(cmd, "%s", err.message);
    }
    double com_w[3], I_w[3][3];
    ss_props_to_world(SS_CONST_M3(R), &w, com_w, I_w);

    if (json) {
        json_t *o = json_object();
        json_object_set_new(o, "method", json_string(method));
        json_object_set_new(o, "shape", json_string(shape_name));
        json_object_set_new(o, "mass_kg", json_real(w.mass));
        json_object_set_new(o, "volume_m3", json_real(w.volume));
        json_object_set_new(o, "capacity_m3", json_real(cap));
        json_object_set_new(o, "fill", json_real(w.volume / cap));
        json_object_set_new(o, "cells", cells >= 0 ? json_integer(cells) : json_null());
        json_object_set_new(o, "grid", cells >= 0 ? cli_json_ints(def.grid, 3) : json_null());
        json_object_set_new(o, "attitude_deg", cli_json_vec3(att_deg));
        json_object_set_new(o, "down_tank", cli_json_vec3(down));
        json_object_set_new(o, "com_tank_m", cli_json_vec3(w.com));
        json_object_set_new(o, "com_world_m", cli_json_vec3(com_w));
        json_object_set_new(o, "inertia_com_tank_kgm2", cli_json_mat3(SS_CONST_M3(w.inertia)));
        json_object_set_new(o, "inertia_com_world_kgm2", cli_json_mat3(SS_CONST_M3(I_w)));
        json_object_set_new(o, "free_surface_area_m2", json_real(w.free_surface_area));
        json_object_set_new(o, "level_m", json_real(w.level));
        return cli_json_print(o);
    }
    printf("tank: %s, method %s", shape_name, method);
    if (cells >= 0)
        printf(", grid %dx%dx%d (%ld cells inside)", def.grid[0], def.grid[1], def.grid[2], cells);
    printf("\nattitude (roll, pitch, yaw): %g, %g, %g deg\n", att_deg[0], att_deg[1], att_deg[2]);
    printf("%-30s %14.6f kg\n", "water mass", w.mass);
    printf("%-30s %14.9f m^3   (fill %.6f of %.9f m^3)\n", "water volume", w.volume, w.volume / cap, cap);
    printf("%-30s %14.6f %14.6f %14.6f  mm\n", "CM, tank axes (x, y, z)", 1e3 * w.com[0], 1e3 * w.com[1], 1e3 * w.com[2]);
    printf("%-30s %14.6f %14.6f %14.6f  mm\n", "CM, world axes (N, E, down)", 1e3 * com_w[0], 1e3 * com_w[1], 1e3 * com_w[2]);
    printf("inertia about CM, tank axes, kg m^2:\n");
    for (int i = 0; i < 3; i++)
        printf("  %16.9f %16.9f %16.9f\n", w.inertia[i][0], w.inertia[i][1], w.inertia[i][2]);
    printf("inertia about CM, world axes, kg m^2:\n");
    for (int i = 0; i < 3; i++)
        printf("  %16.9f %16.9f %16.9f\n", I_w[i][0], I_w[i][1], I_w[i][2]);
    printf("%-30s %14.9f m^2\n", "free-surface area", w.free_surface_area);
    return CLI_OK;
}
