/* subsim run: one scenario on one engine, or the three mass conditions overlaid. */
#define _POSIX_C_SOURCE 200809L
#include "cli_cmds.h"
#include "cli_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli_scenario.h"
#include "subsim/runner.h"
#include "subsim_io/plots.h"
#include "runner_view.h"
#include "subsim_io/results.h"
#include "subsim_io/scenario_find.h"
#include "subsim_io/scenario_io.h"

static const char *RUN_HELP =
    "usage: subsim run SCENARIO [--engine ref|ode|bullet] [--integrator NAME] [--dt S]\n"
    "                  [--duration S] [--condition 1|2|3|all] [--out DIR] [--force]\n"
    "                  [--set KEY=VALUE ...] [--no-plots] [--quiet]\n"
    "\n"
    "SCENARIO is a scenario file, or a name such as bb2_emergency_rise looked up as NAME.yaml in\n"
    "the current directory, then ./scenarios/, then the installed share/subsim/scenarios/.\n"
    "Runs the scenario and writes, into DIR (default results/<scenario>/<engine>-c<condition>/,\n"
    "or <engine>-<integrator>-c<condition>/ for an engine integrator other than the default;\n"
    "<scenario> is the scenario's name with every character other than letters, digits, '_',\n"
    "'-' and '.' made '_', so it stays inside results/):\n"
    "  trajectory.csv  t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg,u_mps,v_mps,w_mps,p_degps,\n"
    "                  q_degps,r_degps,mass_kg,xg_m,yg_m,zg_m,ixx_kgm2,iyy_kgm2,izz_kgm2, then\n"
    "                  ixy..iyz, buoyancy_n, weight_n, submerged_fraction, xb..zb_m, thrust_n.\n"
    "                  Position of the body origin O in NED (z is its depth); velocities in body\n"
    "                  axes about O; mass properties of the whole boat (CG in body axes, inertia\n"
    "                  about the CG).\n"
    "  tanks.csv       per tank and output time: water mass, CG (body), inertia about its CG\n"
    "                  (body axes), rate, level and free-surface area.\n";
static const char *RUN_HELP_SUMMARY =
    "  summary.json    scenario, engine, integrator, integrator_detail, condition, dt_s, steps,\n"
    "                  sim_time_s, wall_time_s, realtime_factor, max_abs_{pitch,roll,yaw}_deg,\n"
    "                  max_abs_pitch_rate_degps, tank_share_iyy (the tanks' water's share of Iyy at\n"
    "                  t = 0), min_depth_m, final_depth_m, surfaced, time_to_surface_s, finite,\n"
    "                  max_incidence_deg, max_drift_deg (while submerged), time_outside_validity_s\n"
    "                  (beyond validity_range_deg, the hydrodynamic model's range: a warning on\n"
    "                  stderr when a run leaves it; docs/physics-model.md); after a\n"
    "                  contact: contact_steps, max_penetration_m, from the contact law\n"
    "                  (docs/contact.md) peak_contact_force_n, impact_impulse_ns,\n"
    "                  impact_max_penetration_m, contact_duration_s, resting_contact_force_n; the\n"
    "                  engine's peak_engine_contact_force_n, final_contact_force_n;\n"
    "                  final_net_buoyancy_n, first_contact_time_s, liftoff_time_s; with scene bodies (bodies.floes, bodies.buoy: ode and\n"
    "                  bullet only) also \"bodies\": per floe max speed, final draft, energies,\n"
    "                  displacement; the buoy's joint error, anchor error and tether tension\n"
    "                  (docs/scenes.md).\n"
    "  contact.csv     contact runs: t_s, contact_force_n (the contact law's), penetration_m,\n"
    "                  points, net_buoyancy_n\n"
    "  fig13_tanks.png, fig14_motions.png (+ contact.png: contact force on a log axis with the\n"
    "                  net buoyancy, depth beside the obstacles) with gnuplot, plots.gp\n"
    "  .subsim-results marks the directory as subsim's: only such a directory is replaced by a\n"
    "                  later run into it\n"
    "  scene.json      the geometry as modelled (hull profile stations, casing, sail, X-stern\n"
    "                  planes, tanks, sea, ice, seabed, floes, buoy), NED/FRD (docs/viewer.md)\n"
    "  bodies.csv      (scene bodies, ode/bullet) per output time each floe's and the buoy's NED\n"
    "                  centre and orientation quaternion\n"
    "  contacts.csv    (contact or scene runs, ode/bullet) per output time each contact point on\n"
    "                  the hull, NED, and its force on the hull (an obstacle's points add up to\n"
    "                  the contact law's force)\n"
    "  view.html       a self-contained 3D player of the run (subsim view --help); with\n"
    "                  --condition all also <engine>-all/view.html with the three overlaid\n"
    "With --condition all the three mass conditions of the seed paper run in turn into\n"
    "<engine>-c1..c3 and the overlaid plots go to <engine>-all/ (or DIR/).\n"
    "Files appear complete or not at all; an interrupted run (Ctrl-C) leaves DIR.partial-PID (the\n"
    "next run into DIR removes those of processes that are gone). An existing DIR that subsim\n"
    "did not write (no .subsim-results), a file, the current directory or a parent of it are\n"
    "refused (exit 2); --force replaces a directory or file that subsim did not write.\n"
    "A plot that cannot be written (gnuplot missing, disk full) is a failure (exit 1; the CSV\n"
    "files stay).\n"
    "\n";
static const char *RUN_HELP_OPTIONS =
    "  --engine E        ref (the reference integrator; free motion only), ode (ODE) or bullet\n"
    "                    (Bullet), when built with libode-dev / libbullet-dev; ode and bullet also\n"
    "                    run the contact scenarios (obstacles.ice, obstacles.seabed)\n"
    "  --integrator I    per engine (an integrator of another engine is an error):\n"
    "                    ref: rk4 (fixed step, the paper's) or adaptive (Dormand-Prince 5(4));\n"
    "                         default the scenario's run.integrator\n"
    "                    ode: dworldstep (dWorldStep, default), quickstep (dWorldQuickStep, 20 SOR\n"
    "                         sweeps) or quickstep<N> (N = 1..10000 sweeps, e.g. quickstep50)\n"
    "                    bullet: stepsimulation (one substep, default) or substeps<N> (N = 1..100:\n"
    "                         stepSimulation(dt, N, dt/N), N substeps of dt/N per step)\n"
    "  --dt S            time step, s (adaptive: the output step)\n"
    "  --duration S      simulated time, s\n"
    "  --condition C     1 weight only, 2 + positional inertia, 3 + own inertia (default), all\n"
    "  --set KEY=VALUE   override any scenario key, e.g. --set initial.position_m=[0,0,20]\n"
    "  --out DIR         the results directory (at most 1023 bytes)\n"
    "  --force           replace DIR even when subsim did not write it\n"
    "  --no-plots        skip the PNG plots\n"
    "  --quiet           no progress line (it is shown only on a terminal anyway)\n"
    "Exit codes: 0 success, 2 bad input, 1 numerical or I/O failure, 130 interrupted.\n";

/* The console line of a run with contact: the contact statistics of summary.json. */
static void print_contact_line(const ssRunSummary *s)
{
    const ssContactStats *c = &s->contacts;
    fputs("  contact: first at t = ", stderr);
    if (isfinite(s->contact.first_contact_s)) fprintf(stderr, "%.3f s", s->contact.first_contact_s);
    else fputs("-", stderr);
    fprintf(stderr, ", %ld steps in contact, max penetration %.2f mm, peak force %.0f N (contact law), final force "
                    "%.1f N (net buoyancy %.1f N)", c->contact_steps, 1e3 * c->max_penetration, s->impact.peak_force,
            c->final_contact_force, c->final_net_buoyancy);
    if (isfinite(s->impact.impulse))
        fprintf(stderr, ", impact %.1f N s over %.3f s", s->impact.impulse, s->impact.duration);
    if (isfinite(s->contact.liftoff_s)) fprintf(stderr, ", lift-off at t = %.3f s", s->contact.liftoff_s);
    fputc('\n', stderr);
}

int cmd_run(int argc, char **argv)
{
    RunArgs a;
    char pmsg[1024];
    int prc = cli_parse_run(argc, argv, &a, pmsg, sizeof pmsg);
    if (prc != CLI_OK) {
        fprintf(stderr, "%s\n", pmsg);
        return prc;
    }
    if (a.help) {
        fputs(RUN_HELP, stdout);
        fputs(RUN_HELP_SUMMARY, stdout);
        fputs(RUN_HELP_OPTIONS, stdout);
        return CLI_OK;
    }
    char spath[4200], where[4400];
    if (cli_scenario_path(a.path, spath, sizeof spath, where, sizeof where) != 0 && !strchr(a.path, '/'))
        return cli_usage_error("run", "scenario '%s' not found (a file, or a name looked up as NAME.yaml in %s)", a.path,
                               where);
    const char *path = spath, *engine = a.engine, *out = a.out;
    int plots = a.plots, quiet = a.quiet;
    if (!ss_run_backend(engine))
        return cli_usage_error("run", "--engine: '%s' is not available in this build (engines: %s)", engine,
                               ss_run_backend_names());

    static ssScenario sc;
    ssIoError ioe;
    memset(&ioe, 0, sizeof ioe);
    if (ss_scenario_load_file(path, a.ov.sets, a.ov.nsets, &sc, &ioe) != SS_OK) {
        fprintf(stderr, "subsim run: %s\n", ioe.message);
        return CLI_USAGE;
    }
    cli_overrides_apply(&a.ov, &sc);
    /* the integrator: ref's goes into the scenario, the engines' into the runner */
    const char *integ = a.integrator_name;
    if (integ && !ss_run_integrator_valid(engine, integ))
        return cli_usage_error("run", "--integrator: '%s' is not an integrator of engine %s (expected %s)", integ,
                               engine, ss_run_integrator_names(engine));
    if (integ && !strcmp(engine, "ref") && a.integrator >= 0) sc.run.integrator = (ssIntegrator)a.integrator;
    const char *eng_integ = strcmp(engine, "ref") ? integ : NULL;
    /* a non-default engine integrator gets its own default directory: <engine>-<integrator>-c<N> */
    char tag[96];
    if (eng_integ && strcmp(eng_integ, ss_run_default_integrator(engine)))
        snprintf(tag, sizeof tag, "%s-%s", engine, eng_integ);
    else
        snprintf(tag, sizeof tag, "%s", engine);
    char sname[sizeof sc.name], desc[400];
    ss_results_dirname(sc.name, sname, sizeof sname);
    ss_scenario_description(path, desc, sizeof desc);
    int conds[3] = {(int)sc.run.condition, 0, 0}, ncond = 1, all = 0;
    if (a.ov.condition == CLI_CONDITION_ALL) {
        conds[0] = 1; conds[1] = 2; conds[2] = 3;
        ncond = 3;
        all = 1;
    }
    sc.run.condition = (ssCondition)conds[0];
    if (ss_scenario_check(&sc, path, &ioe) != SS_OK) {
        fprintf(stderr, "subsim run: %s\n", ioe.message);
        return CLI_USAGE;
    }

    /* every output directory, checked before anything runs: too long, or there and not subsim's */
    char dirs[4][SS_RESULTS_PATH_MAX + 2], msg[1024];
    const unsigned rflags = a.force ? SS_RESULTS_REPLACE_ANY : 0;
    for (int k = 0; k < ncond + (all && plots); k++) {
        int w;
        char leaf[128];
        if (k < ncond) snprintf(leaf, sizeof leaf, "%s-c%d", tag, conds[k]);
        else snprintf(leaf, sizeof leaf, "%s-all", tag);
        if (out && !all) w = snprintf(dirs[k], sizeof dirs[k], "%s", out);
        else if (out) w = snprintf(dirs[k], sizeof dirs[k], "%s/%s", out, leaf);
        else w = snprintf(dirs[k], sizeof dirs[k], "results/%s/%s", sname, leaf);
        if (w < 0 || (size_t)w > SS_RESULTS_PATH_MAX)
            return cli_usage_error("run", "--out: the results directory name would be %d bytes long, over the limit of "
                                   "%d bytes", w, SS_RESULTS_PATH_MAX);
        ssError te = {0};
        if (ss_results_check_target(dirs[k], rflags, &te) != SS_OK)
            return cli_usage_error("run", "%s%s", out ? "--out: " : "", te.message);
    }

    const volatile sig_atomic_t *stop = cli_install_signal_handlers();
    int progress = !quiet && isatty(STDERR_FILENO);
    int rc_all = CLI_OK;
    for (int k = 0; k < ncond; k++) {
        sc.run.condition = (ssCondition)conds[k];
        ssRunOptions ro = ss_default_run_options();
        ro.scenario_path = path;
        ro.engine = engine;
        ro.out_dir = dirs[k];
        ro.progress = progress;
        ro.plots = plots && !all;
        ro.integrator = eng_integ;
        ro.force = a.force;
        ro.description = desc;
        ro.build_notice = !quiet;
        ro.stop = stop;
        ssRunSummary s;
        ssError err = {0};
        if (!quiet) fprintf(stderr, "subsim run: %s, engine %s%s%s, condition %d -> %s\n", sc.name, engine,
                            eng_integ ? " " : "", eng_integ ? eng_integ : "", conds[k], dirs[k]);
        const ssStatus st = ss_runner_run(&sc, &ro, NULL, &s, &err);
        const int rc = ss_run_exit_code(st);
        /* a failed run's whole story is in s.failure (ssError's message is shorter) */
        if (st == SS_ERR_NUMERIC && s.failure[0]) snprintf(msg, sizeof msg, "numerical failure: %s", s.failure);
        else snprintf(msg, sizeof msg, "%s", err.message);
        if (rc == CLI_USAGE && s.error.status != SS_OK) {
            /* a model-build or guard error names an ssScenario struct path: the option that set
             * it, or the file's key and line (io/ maps it through the key table) */
            const char *f = s.error.field, *m = s.error.message;
            size_t fl = strlen(f);
            if (fl && !strncmp(m, f, fl) && !strncmp(m + fl, ": ", 2)) m += fl + 2;
            if (!strcmp(f, "run.dt") && a.ov.ndt > 0)
                fprintf(stderr, "subsim run: --dt %g: %s\n", sc.run.dt, m);
            else if (!strcmp(f, "run.duration") && a.ov.have_duration)
                fprintf(stderr, "subsim run: --duration %g: %s\n", sc.run.duration, m);
            else {
                ss_scenario_report(path, a.ov.sets, a.ov.nsets, &s.error, &ioe);
                fprintf(stderr, "subsim run: %s\n", ioe.message);
            }
            return rc;
        }
        /* a complete run whose plots or commit failed (SS_ERR_IO) still gets its summary lines */
        if (rc != 0 && !(st == SS_ERR_IO && !s.failure[0] && s.finite && !s.interrupted && s.steps > 0)) {
            fprintf(stderr, "subsim run: %s\n", msg);
            return rc;
        }
        if (s.validity.left) /* once per run: the hydrodynamic model's range was left */
            fprintf(stderr, "subsim run: warning: condition %d left the hydrodynamic model's range "
                    "(|incidence|, |drift| <= %.0f deg) at t = %.2f s: largest incidence %.1f deg, "
                    "drift %.1f deg, %.2f s outside (summary.json)\n", conds[k],
                    s.validity.range.max_incidence * 57.29577951308232, s.validity.first_exit,
                    s.validity.max_incidence * 57.29577951308232,
                    s.validity.max_drift * 57.29577951308232, s.validity.time_outside);
        if (rc != 0) rc_all = rc; /* the run itself is complete; its plots or the commit failed */
        if (!quiet) {
            fprintf(stderr, "  %ld steps, %.2f s simulated in %.2f s (%.0fx real time); max |pitch| %.2f deg, |roll| %.2f deg; ",
                    s.steps, s.sim_time, s.wall_time, s.wall_time > 0 ? s.sim_time / s.wall_time : 0.0,
                    s.max_abs_pitch_deg, s.max_abs_roll_deg);
            if (s.surfaced) fprintf(stderr, "surfaced at t = %.2f s\n", s.time_to_surface);
            else fprintf(stderr, "did not surface (final depth %.2f m)\n", s.final_depth);
            if (s.has_contacts) print_contact_line(&s);
        }
        if (rc != 0) {
            fprintf(stderr, "subsim run: %s\n", msg);
            return rc;
        }
    }
    if (all && plots) {
        const char *odir = dirs[ncond];
        ssResultsDir rd;
        ssError re = {0};
        if (ss_results_begin_flags(&rd, odir, rflags, &re) != SS_OK) {
            fprintf(stderr, "subsim run: %s\n", re.message);
            return CLI_FAILURE;
        }
        char rel[3][128], lab[3][32];
        ssPlotRun pr[3];
        for (int k = 0; k < 3; k++) {
            /* the partial dir is a sibling of the condition dirs */
            snprintf(rel[k], sizeof rel[k], "../%s-c%d", tag, conds[k]);
            snprintf(lab[k], sizeof lab[k], "condition %d", conds[k]);
            pr[k].label = lab[k];
            pr[k].dir = rel[k];
        }
        const char *names[SS_MAX_TANKS];
        for (int k = 0; k < sc.boat.n_tanks; k++) names[k] = sc.boat.tanks[k].name;
        char title[128];
        snprintf(title, sizeof title, "%s, conditions 1-3", sc.name);
        ssRunPlotSpec ps = {pr, 3, sc.boat.n_tanks, names, title, desc, SS_SCENARIO_HAS_OBSTACLES(&sc),
                            {sc.obstacles.ice.enabled ? sc.env.sea_level_z + sc.obstacles.ice.underside_depth : (double)NAN,
                             sc.obstacles.seabed.enabled ? sc.env.sea_level_z + sc.obstacles.seabed.depth : (double)NAN}};
        if (ss_plot_run_figures(&ps, rd.partial_dir, &re) != SS_OK) {
            fprintf(stderr, "subsim run: overlaid plots not written: %s\n", re.message);
            ss_results_abort(&rd);
            return CLI_FAILURE;
        }
        const char *vd[3] = {dirs[0], dirs[1], dirs[2]}, *vl[3] = {lab[0], lab[1], lab[2]};
        runner_view_dirs(&rd, vd, vl, 3); /* the three conditions overlaid in view.html */
        if (ss_results_commit(&rd, &re) != SS_OK) {
            fprintf(stderr, "subsim run: %s\n", re.message);
            return CLI_FAILURE;
        }
        if (!quiet) fprintf(stderr, "subsim run: overlaid plots in %s/\n", odir);
    }
    return rc_all;
}
