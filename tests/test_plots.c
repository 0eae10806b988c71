/* The plots and console reports that compare at a glance (issue 14 item 4, issue 15 item 11):
 * argv[1] is the subsim binary, argv[2] the project source dir (the runs start there, so the
 * scenarios are also found by name through ./scenarios/).
 *  (a) a single run: no one-entry legend, titles from the scenario's name and description (no
 *      paper citation), the scenario's tank names, complete PNGs;
 *  (b) a contact run: contact.csv, contact.png with the force on a log axis, |net buoyancy| and
 *      the seabed's depth; the console line has the contact summary;
 *  (c) compare: a difference-from-ground-truth panel per quantity (plotdata/), error vs dt with
 *      a marker per pair and guide slopes of order 1, 2 and 4, black only for the reference,
 *      RK4's order shown as "-" at the ground truth's accuracy; a contact compare's
 *      contact_force.png with the net buoyancy line and the obstacle on depth.png;
 *  (d) scenario-keys has a description column. */
#define _GNU_SOURCE
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ss_test.h"
#include "ss_test_proc.h"
#include "subsim_io/plots.h"

static const char *bin;
static char src[4096];
static char tmpdir[400];
static char outbuf[1 << 20];

/* `subsim ARGS...` in the source dir; exit code, stdout+stderr in outbuf. */
static int run(const char *const *args)
{
    char outp[600];
    snprintf(outp, sizeof outp, "%s/out.txt", tmpdir);
    return ss_test_run(bin, args, src, outp, 0, outbuf, sizeof outbuf);
}

/* dir/file, whole (malloc'd) or NULL */
static char *slurp(const char *dir, const char *file)
{
    char p[1200];
    snprintf(p, sizeof p, "%s/%s", dir, file);
    return ss_test_slurp(p, NULL);
}

static int png_ok(const char *dir, const char *file)
{
    char p[1200];
    snprintf(p, sizeof p, "%s/%s", dir, file);
    return ss_png_complete(p);
}

static int count(const char *hay, const char *needle)
{
    int c = 0;
    for (const char *p = hay; (p = strstr(p, needle)) != NULL; p++) c++;
    return c;
}

/* The text between `from` and the next `to` (malloc'd; empty if absent). */
static char *section(const char *text, const char *from, const char *to)
{
    const char *a = text ? strstr(text, from) : NULL;
    if (!a) return calloc(1, 1);
    const char *b = strstr(a + strlen(from), to);
    size_t n = b ? (size_t)(b - a) : strlen(a);
    char *s = malloc(n + 1);
    memcpy(s, a, n);
    s[n] = '\0';
    return s;
}

static void test_single_run(void)
{
    char out[600], scen[4200], custom[700];
    snprintf(out, sizeof out, "%s/single", tmpdir);
    /* the scenario by name (./scenarios/bb2_emergency_rise.yaml), custom tank names */
    snprintf(scen, sizeof scen, "%s/scenarios/bb2_emergency_rise.yaml", src);
    snprintf(custom, sizeof custom, "%s/tanks.yaml", tmpdir);
    char *b = slurp(src, "scenarios/bb2_emergency_rise.yaml");
    SS_CHECK("single run: the scenario file is readable", b != NULL);
    if (!b) return;
    FILE *f = fopen(custom, "w");
    char *p1 = strstr(b, "- name: tank1"), *p2 = strstr(b, "- name: tank2");
    if (f && p1 && p2) {
        fprintf(f, "%.*s- name: forward_mbt%.*s- name: aft_mbt%s", (int)(p1 - b), b, (int)(p2 - p1 - 13), p1 + 13,
                p2 + 13);
        fclose(f);
    }
    free(b);
    const char *a[] = {"run", "bb2_emergency_rise", "--duration", "2", "--quiet", "--out", out, NULL};
    SS_CHECK_EQ_INT("single run by name: exit code", 0, run(a));
    char *gp = slurp(out, "plots.gp");
    SS_CHECK("single run: plots.gp written", gp != NULL);
    if (!gp) return;
    SS_CHECK("single run: no paper citation in the titles", strstr(gp, "cf. paper") == NULL);
    SS_CHECK("single run: the title has the scenario's description",
             strstr(gp, "BB2 1/20 emergency rise, prescribed blow of two tanks") != NULL);
    char *motions = section(gp, "set output 'fig14_motions.png'", "unset multiplot");
    SS_CHECK_EQ_INT("single run: no legend on the motion panels (one entry each)", 0,
                    count(motions, "set key outside"));
    SS_CHECK_EQ_INT("single run: every motion panel says unset key", 9, count(motions, "unset key"));
    free(motions);
    SS_CHECK("single run: the tanks' legend has their names", strstr(gp, "title 'tank1'") != NULL);
    SS_CHECK("single run: fig13_tanks.png complete", png_ok(out, "fig13_tanks.png"));
    SS_CHECK("single run: fig14_motions.png complete", png_ok(out, "fig14_motions.png"));
    free(gp);
    const char *a2[] = {"run", custom, "--duration", "1", "--quiet", "--out", out, NULL};
    SS_CHECK_EQ_INT("custom tank names: exit code", 0, run(a2));
    gp = slurp(out, "plots.gp");
    SS_CHECK("custom tank names: in the legend", gp && strstr(gp, "'forward_mbt'") && strstr(gp, "'aft_mbt'"));
    SS_CHECK("custom tank names: no 'tank 1' label", gp && !strstr(gp, "'tank 1'"));
    free(gp);
}

static void test_contact_run(void)
{
    char out[600];
    snprintf(out, sizeof out, "%s/contact", tmpdir);
    const char *a[] = {"run", "seabed_liftoff", "--engine", "ode", "--duration", "8", "--out", out, NULL};
    int rc = run(a);
    if (rc == 2 && strstr(outbuf, "not available")) {
        printf("contact run: ODE not built in; skipped\n");
        return;
    }
    SS_CHECK_EQ_INT("contact run: exit code", 0, rc);
    SS_CHECK("contact run: the console line has the contact summary",
             strstr(outbuf, "contact: first at t = ") && strstr(outbuf, "max penetration") &&
                 strstr(outbuf, "lift-off at t = "));
    char *csv = slurp(out, "contact.csv");
    SS_CHECK("contact run: contact.csv with its header",
             csv && !strncmp(csv, "t_s,contact_force_n,penetration_m,points,net_buoyancy_n\n", 56));
    SS_CHECK("contact run: contact.csv has rows", csv && count(csv, "\n") > 100);
    free(csv);
    char *gp = slurp(out, "plots.gp");
    SS_CHECK("contact run: contact.png drawn on a log axis", gp && strstr(gp, "set output 'contact.png'") &&
                                                                  strstr(gp, "set logscale y"));
    SS_CHECK("contact run: with |net buoyancy|", gp && strstr(gp, "net buoyancy"));
    SS_CHECK("contact run: the seabed's depth beside the boat's", gp && strstr(gp, "title 'seabed'"));
    free(gp);
    SS_CHECK("contact run: contact.png complete", png_ok(out, "contact.png"));
}

static void test_compare(void)
{
    char out[600];
    snprintf(out, sizeof out, "%s/cmp", tmpdir);
    const char *a[] = {"compare", "bb2_emergency_rise", "--engines", "ref,ode,bullet", "--dt", "0.004,0.002",
                       "--duration", "4", "--quiet", "--out", out, NULL};
    SS_CHECK_EQ_INT("compare: exit code", 0, run(a));
    char *gp = slurp(out, "compare.gp");
    SS_CHECK("compare: compare.gp written", gp != NULL);
    if (!gp) return;
    for (int o = 1; o <= 4; o *= 2) {
        char w[64], s[64];
        snprintf(s, sizeof s, "slope %d (order %d)", o, o);
        snprintf(w, sizeof w, "compare: guide slope of order %d", o);
        SS_CHECK(w, strstr(gp, s) != NULL);
    }
    char *evd = section(gp, "set output 'error_vs_dt.png'", "set datafile separator ','");
    int distinct = 0;
    const char *pts[] = {" pt 6 ", " pt 4 ", " pt 8 ", " pt 12 ", " pt 2 "};
    for (int i = 0; i < 5; i++) distinct += strstr(evd, pts[i]) != NULL;
    SS_CHECK("compare: error vs dt has a distinct marker per pair (>= 3 pairs)", distinct >= 3);
    free(evd);
    /* black is the reference's alone (and the ground truth's accuracy line) */
    int black = 0, black_ref = 0;
    for (char *p = gp; (p = strstr(p, "lc rgb '#000000'")) != NULL; p++) {
        black++;
        char *eol = strchr(p, '\n');
        char *sol = p;
        while (sol > gp && sol[-1] != '\n') sol--;
        size_t n = eol ? (size_t)(eol - sol) : strlen(sol);
        char line[2000];
        snprintf(line, sizeof line, "%.*s", (int)(n < sizeof line - 1 ? n : sizeof line - 1), sol);
        if (strstr(line, "ground truth")) black_ref++;
    }
    SS_CHECK("compare: black only for the ground truth", black > 0 && black == black_ref);
    SS_CHECK("compare: a difference panel per quantity (log |d|)", count(gp, "difference from the ground truth") == 5);
    char *d0 = slurp(out, "plotdata/diff-0.csv");
    SS_CHECK("compare: plotdata/diff-0.csv", d0 && !strncmp(d0, "t_s,dz_m,", 9));
    free(d0);
    free(gp);
    const char *pngs[] = {"depth.png", "pitch.png", "roll.png", "yaw.png", "surge.png", "error_vs_dt.png"};
    for (int i = 0; i < 6; i++) {
        char w[80];
        snprintf(w, sizeof w, "compare: %s complete", pngs[i]);
        SS_CHECK(w, png_ok(out, pngs[i]));
    }
    char *rep = slurp(out, "report.md");
    char *rk = rep ? strstr(rep, "| ref | rk4 | 0.004 |") : NULL;
    char *eol = rk ? strchr(rk, '\n') : NULL;
    SS_CHECK("compare: RK4 at the ground truth's accuracy: order shown as -",
             rk && eol && eol - rk > 6 && !strncmp(eol - 5, "| - |", 5));
    if (rk && eol) printf("report: %.*s\n", (int)(eol - rk), rk);
    free(rep);
}

static void test_compare_contact(void)
{
    char out[600];
    snprintf(out, sizeof out, "%s/cmpc", tmpdir);
    const char *a[] = {"compare", "seabed_liftoff", "--engines", "ode", "--dt", "0.004,0.002", "--duration", "8",
                       "--quiet", "--out", out, NULL};
    int rc = run(a);
    if (rc == 2) {
        printf("contact compare: ODE not built in; skipped\n");
        return;
    }
    SS_CHECK_EQ_INT("contact compare: exit code", 0, rc);
    char *gp = slurp(out, "compare.gp");
    SS_CHECK("contact compare: contact_force.png with the net buoyancy line",
             gp && strstr(gp, "set output 'contact_force.png'") && strstr(gp, "title 'net buoyancy"));
    SS_CHECK("contact compare: the seabed on depth.png", gp && strstr(gp, "title 'seabed'"));
    SS_CHECK("contact compare: differences from the baseline", gp && strstr(gp, "difference from the baseline"));
    free(gp);
    SS_CHECK("contact compare: contact_force.png complete", png_ok(out, "contact_force.png"));
}

static void test_keys(void)
{
    const char *a[] = {"scenario-keys", NULL};
    SS_CHECK_EQ_INT("scenario-keys: exit code", 0, run(a));
    SS_CHECK("scenario-keys: a DESCRIPTION column", strstr(outbuf, "DESCRIPTION\n") != NULL);
    char *line = strstr(outbuf, "\nrun.dt_s ");
    char *eol = line ? strchr(line + 1, '\n') : NULL;
    SS_CHECK("scenario-keys: run.dt_s has its description on its line", line && eol && eol - line > 120);
}

int main(int argc, char **argv)
{
    const int setup = ss_test_cli_setup(argc, argv, &bin, src, sizeof src, tmpdir, sizeof tmpdir, "subsim_plots");
    if (setup) return setup;
    test_single_run();
    test_contact_run();
    test_compare();
    test_compare_contact();
    test_keys();
    return ss_test_scratch_end(ss_test_finish("plots"), tmpdir);
}
