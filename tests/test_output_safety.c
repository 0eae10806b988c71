/* Output safety of the CLI (issue 15 items 1-6): no user string reaches a shell or gnuplot as
 * code, no user data is lost, plotting failures are failures.
 * argv[1] is the subsim binary, argv[2] the project source dir (scenarios/).
 *  (a) --out with quotes, $(...), backticks, ';' and a newline: the payload creates no file, the
 *      run writes exactly that directory;
 *  (b) payloads in every string of a scenario (name, description, tank names) through run and
 *      compare, and gnuplot run again on the plots.gp / compare.gp left behind: no file created;
 *  (c) names that would leave results/ (`../../escaped`, absolute, with '/') stay inside it;
 *  (d) --out at a directory or file subsim did not write is refused (exit 2, untouched), --force
 *      replaces it; `.`, `/` and the current directory's parents are refused;
 *  (e) DIR.partial-PID / DIR.old-PID of dead processes are removed, a live one's kept;
 *  (f) 200 concurrent pairs of commits into one directory (library level, fork) and 6 concurrent
 *      runs into one --out (CLI): every one succeeds, nothing partial is left;
 *  (g) an --out over the limit is an error, nothing is created at its truncation;
 *  (h) a file-size limit (RLIMIT_FSIZE, like a full disk) while plotting: exit 1, no incomplete
 *      PNG left; with root, the same on a small tmpfs. */
#define _GNU_SOURCE
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ss_test.h"
#include "ss_test_proc.h"
#include "subsim_io/plots.h"
#include "subsim_io/results.h"

static const char *bin;
static char src[4096];
static char tmpdir[400];
static char outbuf[65536];
static long fsize_limit = 0; /* RLIMIT_FSIZE for the next child, 0: none */

/* Runs `subsim ARGS...` (NULL-terminated) in directory dir (NULL: tmpdir); exit code, output in outbuf. */
static int run_in(const char *dir, const char *const *args)
{
    char outp[4200];
    snprintf(outp, sizeof outp, "%s/out.txt", tmpdir);
    return ss_test_run(bin, args, dir ? dir : tmpdir, outp, fsize_limit, outbuf, sizeof outbuf);
}

static int run(const char *const *args) { return run_in(NULL, args); }

static int exists(const char *path)
{
    struct stat st;
    return lstat(path, &st) == 0;
}

static void in_tmp(char *out, size_t n, const char *rel)
{
    snprintf(out, n, "%s/%s", tmpdir, rel);
}

/* 1 when name is a file a payload would create: "pwn_" and letters, digits, '_' only. */
static int payload_name(const char *name)
{
    return !strncmp(name, "pwn_", 4) && strspn(name, "abcdefghijklmnopqrstuvwxyz0123456789_") == strlen(name);
}

/* Number of entries of dir whose name contains `part` (NULL: payload_name), searched recursively. */
static int count_named(const char *dir, const char *part)
{
    DIR *d = opendir(dir);
    if (!d) return 0;
    int c = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        if (part ? strstr(e->d_name, part) != NULL : payload_name(e->d_name)) c++;
        char p[8200];
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        struct stat st;
        if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode)) c += count_named(p, part);
    }
    closedir(d);
    return c;
}

/* scenarios/NAME.yaml with lines replaced: each (from, to) pair replaces the first line that
 * starts with `from` (to NULL: dropped). Written to tmpdir/OUT. */
static void scenario_variant(const char *name, const char *out, const char *const *pairs, int npairs)
{
    char p[4200];
    snprintf(p, sizeof p, "%s/scenarios/%s.yaml", src, name);
    char *b = ss_test_slurp(p, NULL);
    if (!b) return;
    char o[4200];
    in_tmp(o, sizeof o, out);
    FILE *f = fopen(o, "w");
    int *done = calloc((size_t)npairs + 1, sizeof(int));
    for (char *line = b; line && *line;) {
        char *nl = strchr(line, '\n');
        size_t len = nl ? (size_t)(nl - line) : strlen(line);
        int replaced = 0;
        for (int i = 0; i < npairs && !replaced; i++) {
            size_t fl = strlen(pairs[2 * i]);
            if (!done[i] && len >= fl && !strncmp(line, pairs[2 * i], fl)) {
                if (pairs[2 * i + 1]) fprintf(f, "%s\n", pairs[2 * i + 1]);
                done[i] = replaced = 1;
            }
        }
        if (!replaced) fprintf(f, "%.*s\n", (int)len, line);
        line = nl ? nl + 1 : NULL;
    }
    fclose(f);
    free(done);
    free(b);
}

/* gnuplot SCRIPT in dir, as the next person would rerun it; its exit code. */
static int rerun_gnuplot(const char *dir, const char *script)
{
    pid_t pid = fork();
    if (pid == 0) {
        if (chdir(dir) != 0) _exit(127);
        int fd = open("/dev/null", O_WRONLY);
        dup2(fd, 1);
        dup2(fd, 2);
        execlp("gnuplot", "gnuplot", script, (char *)NULL);
        _exit(127);
    }
    int st = 0;
    waitpid(pid, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : 1000;
}

/* ---- (a) payloads in --out ---- */
static void test_out_payloads(void)
{
    char scen[4200];
    snprintf(scen, sizeof scen, "%s/scenarios/bb2_emergency_rise.yaml", src);
    char payloads[5][1000];
    snprintf(payloads[0], sizeof payloads[0], "x'$(touch %s/pwn_out0)'y", tmpdir);
    snprintf(payloads[1], sizeof payloads[1], "x`touch %s/pwn_out1`y", tmpdir);
    snprintf(payloads[2], sizeof payloads[2], "x'; touch %s/pwn_out2; echo '", tmpdir);
    snprintf(payloads[3], sizeof payloads[3], "x\"$(touch %s/pwn_out3)\"\ny", tmpdir);
    snprintf(payloads[4], sizeof payloads[4], "%s/abs'$(touch %s/pwn_out4)'dir", tmpdir, tmpdir);
    for (int i = 0; i < 5; i++) {
        const char *a[] = {"run", scen, "--duration", "0.3", "--quiet", "--out", payloads[i], NULL};
        int rc = run(a);
        char w[200];
        snprintf(w, sizeof w, "--out payload %d: exit code", i);
        SS_CHECK_EQ_INT(w, 0, rc);
        if (rc != 0) fprintf(stderr, "%s", outbuf);
        char p[8200];
        if (payloads[i][0] == '/') snprintf(p, sizeof p, "%s/fig14_motions.png", payloads[i]);
        else snprintf(p, sizeof p, "%s/%s/fig14_motions.png", tmpdir, payloads[i]);
        snprintf(w, sizeof w, "--out payload %d: the plots are in exactly that directory", i);
        SS_CHECK(w, ss_png_complete(p));
    }
    SS_CHECK_EQ_INT("--out payloads: no file created by a payload", 0, count_named(tmpdir, NULL));
}

/* ---- (b) payloads in the scenario's strings ---- */
static void test_scenario_payloads(void)
{
    char name[300], desc[600];
    snprintf(name, sizeof name, "name: \"a' ; system 'touch pwn_name' ; print '\"");
    snprintf(desc, sizeof desc,
             "description: \"d' . system('touch pwn_desc') . ' `touch pwn_bq` @x $(touch pwn_sh) \\\" ; touch pwn_dq\"");
    const char *pairs[] = {"name: bb2_emergency_rise", name, "description:", desc,
                           "    - name: tank1", "    - name: \"' . system('touch pwn_t1') . '\"",
                           "    - name: tank2", "    - name: \"`touch pwn_t2`\""};
    scenario_variant("bb2_emergency_rise", "payload.yaml", pairs, 4);
    const char *v[] = {"validate", "payload.yaml", NULL};
    int vrc = run(v);
    SS_CHECK("scenario payloads: validate exits 0 or refuses (2)", vrc == 0 || vrc == 2);
    const char *a[] = {"run", "payload.yaml", "--duration", "0.3", "--quiet", "--out", "P1", NULL};
    int rc = run(a);
    SS_CHECK("scenario payloads: run exits 0 or refuses (2)", rc == 0 || rc == 2);
    const char *c[] = {"compare", "payload.yaml", "--engines", "ref", "--dt", "0.05", "--duration", "0.5",
                       "--quiet", "--out", "P2", NULL};
    int crc = run(c);
    SS_CHECK("scenario payloads: compare exits 0 or refuses (2)", crc == 0 || crc == 2);
    char d[4200];
    if (rc == 0) {
        in_tmp(d, sizeof d, "P1/fig13_tanks.png");
        SS_CHECK("scenario payloads: run wrote its plots", ss_png_complete(d));
        in_tmp(d, sizeof d, "P1");
        SS_CHECK_EQ_INT("scenario payloads: plots.gp rerun by gnuplot exits 0", 0, rerun_gnuplot(d, "plots.gp"));
    }
    if (crc == 0) {
        in_tmp(d, sizeof d, "P2");
        SS_CHECK_EQ_INT("scenario payloads: compare.gp rerun by gnuplot exits 0", 0, rerun_gnuplot(d, "compare.gp"));
    }
    /* the default directory of a run without --out: the name's characters made safe */
    const char *a2[] = {"run", "payload.yaml", "--duration", "0.3", "--quiet", NULL};
    int rc2 = run(a2);
    SS_CHECK("scenario payloads: run without --out exits 0 or refuses (2)", rc2 == 0 || rc2 == 2);
    SS_CHECK_EQ_INT("scenario payloads: no file created by a payload (run, compare, gnuplot rerun)", 0,
                    count_named(tmpdir, NULL));
    printf("scenario payloads: validate %d, run %d, compare %d\n", vrc, rc, crc);
}

/* ---- (c) names that would leave results/ ---- */
static void test_name_escape(void)
{
    char sub[4200];
    in_tmp(sub, sizeof sub, "esc/work");
    ss_mkdirs(sub);
    char absname[1000];
    snprintf(absname, sizeof absname, "name: \"%s/abs_escape\"", tmpdir);
    const char *names[3] = {"name: ../../escaped", absname, "name: a/b"};
    const char *outside[3] = {"escaped", "abs_escape", "esc/work/a"};
    for (int i = 0; i < 3; i++) {
        const char *pairs[] = {"name: bb2_emergency_rise", names[i]};
        scenario_variant("bb2_emergency_rise", "esc/work/n.yaml", pairs, 1);
        const char *a[] = {"run", "n.yaml", "--duration", "0.2", "--quiet", "--no-plots", NULL};
        int rc = run_in(sub, a);
        char w[6000], p[4200];
        snprintf(w, sizeof w, "name %d (%s): exit code", i, names[i]);
        SS_CHECK_EQ_INT(w, 0, rc);
        in_tmp(p, sizeof p, outside[i]);
        snprintf(w, sizeof w, "name %d (%s): nothing written outside results/ (%s)", i, names[i], p);
        SS_CHECK(w, !exists(p));
        char res[4200];
        in_tmp(res, sizeof res, "esc/work/results");
        snprintf(w, sizeof w, "name %d: its results are under results/", i);
        SS_CHECK(w, count_named(res, "summary.json") == i + 1);
    }
}

/* ---- (d) directories and files subsim did not write ---- */
static void test_refuse_foreign(void)
{
    char scen[4200], proj[4200], note[4200], file[4200];
    snprintf(scen, sizeof scen, "%s/scenarios/bb2_emergency_rise.yaml", src);
    in_tmp(proj, sizeof proj, "proj");
    ss_mkdirs(proj);
    in_tmp(note, sizeof note, "proj/notes.txt");
    ss_test_write_file(note, "my notes\n");
    const char *a[] = {"run", scen, "--duration", "0.2", "--quiet", "--no-plots", "--out", "proj", NULL};
    SS_CHECK_EQ_INT("foreign directory: refused with exit 2", 2, run(a));
    SS_CHECK("foreign directory: the message says why", strstr(outbuf, "not a subsim results directory") != NULL);
    SS_CHECK("foreign directory: its files are untouched", exists(note));
    /* the current directory (a project folder) */
    const char *a2[] = {"run", scen, "--duration", "0.2", "--quiet", "--no-plots", "--out", proj, NULL};
    SS_CHECK_EQ_INT("--out $PWD: refused with exit 2", 2, run_in(proj, a2));
    SS_CHECK("--out $PWD: its files are untouched", exists(note));
    const char *dots[] = {".", "..", "/", "proj/.", "proj/.."};
    for (int i = 0; i < 5; i++) {
        const char *a3[] = {"run", scen, "--duration", "0.2", "--quiet", "--no-plots", "--out", dots[i], "--force", NULL};
        char w[200];
        snprintf(w, sizeof w, "--out %s --force: refused with exit 2", dots[i]);
        SS_CHECK_EQ_INT(w, 2, run_in(proj, a3));
    }
    SS_CHECK("--out . / .. /: the project's files are untouched", exists(note));
    SS_CHECK_EQ_INT("--out . / .. /: no partial directory left", 0, count_named(tmpdir, ".partial-"));
    /* a file */
    in_tmp(file, sizeof file, "afile");
    ss_test_write_file(file, "data\n");
    const char *a4[] = {"run", scen, "--duration", "0.2", "--quiet", "--no-plots", "--out", "afile", NULL};
    SS_CHECK_EQ_INT("--out at a file: refused with exit 2", 2, run(a4));
    char *b = ss_test_slurp(file, NULL);
    SS_CHECK("--out at a file: unchanged", b && !strcmp(b, "data\n"));
    free(b);
    /* a directory subsim wrote is replaced */
    const char *a5[] = {"run", scen, "--duration", "0.2", "--quiet", "--no-plots", "--out", "mine", NULL};
    SS_CHECK_EQ_INT("own directory: first run", 0, run(a5));
    SS_CHECK_EQ_INT("own directory: rerun replaces it", 0, run(a5));
    char mk[4200];
    in_tmp(mk, sizeof mk, "mine/" SS_RESULTS_MARKER);
    SS_CHECK("own directory: marked", exists(mk));
    /* --force replaces the foreign directory */
    const char *a6[] = {"run", scen, "--duration", "0.2", "--quiet", "--no-plots", "--out", "proj", "--force", NULL};
    SS_CHECK_EQ_INT("foreign directory with --force: replaced", 0, run(a6));
    SS_CHECK("foreign directory with --force: now a results directory", !exists(note) && ss_results_is_marked(proj));
    /* compare refuses the same way */
    ss_mkdirs(proj);
    in_tmp(note, sizeof note, "proj2/keep.txt");
    in_tmp(file, sizeof file, "proj2");
    ss_mkdirs(file);
    ss_test_write_file(note, "keep\n");
    const char *c[] = {"compare", scen, "--engines", "ref", "--dt", "0.05", "--duration", "0.5", "--quiet",
                       "--out", "proj2", NULL};
    SS_CHECK_EQ_INT("compare into a foreign directory: refused with exit 2", 2, run(c));
    SS_CHECK("compare into a foreign directory: its files are untouched", exists(note));
    /* an empty directory (mkdir out; subsim run ... --out out) holds nothing to lose */
    in_tmp(file, sizeof file, "empty");
    ss_mkdirs(file);
    const char *a7[] = {"run", scen, "--duration", "0.2", "--quiet", "--no-plots", "--out", "empty", NULL};
    SS_CHECK_EQ_INT("an empty directory: accepted", 0, run(a7));
}

/* ---- (e) stale partial directories ---- */
static void test_stale(void)
{
    pid_t dead = fork();
    if (dead == 0) _exit(0);
    waitpid(dead, NULL, 0);
    char p1[4200], p2[4200], p3[4200], f[4300], scen[4200];
    snprintf(scen, sizeof scen, "%s/scenarios/bb2_emergency_rise.yaml", src);
    snprintf(p1, sizeof p1, "%s/S.partial-%ld", tmpdir, (long)dead);
    snprintf(p2, sizeof p2, "%s/S.old-%ld", tmpdir, (long)dead);
    snprintf(p3, sizeof p3, "%s/S.partial-%ld", tmpdir, (long)getpid()); /* alive: ours */
    ss_mkdirs(p1);
    ss_mkdirs(p2);
    ss_mkdirs(p3);
    snprintf(f, sizeof f, "%s/trajectory.csv", p1);
    ss_test_write_file(f, "t_s\n");
    const char *a[] = {"run", scen, "--duration", "0.2", "--quiet", "--no-plots", "--out", "S", NULL};
    SS_CHECK_EQ_INT("stale partials: run exit code", 0, run(a));
    SS_CHECK("stale partials: DIR.partial-PID of a dead process removed", !exists(p1));
    SS_CHECK("stale partials: DIR.old-PID of a dead process removed", !exists(p2));
    SS_CHECK("stale partials: a live process's partial kept", exists(p3));
}

/* ---- (f) concurrent commits ---- */
static void test_concurrent(void)
{
    char dir[4200];
    in_tmp(dir, sizeof dir, "conc/out");
    const int pairs = ss_test_quick() ? 20 : 200;
    pid_t pids[400];
    for (int i = 0; i < 2 * pairs; i++) {
        pids[i] = fork();
        if (pids[i] == 0) {
            ssResultsDir rd;
            if (ss_results_begin(&rd, dir, NULL) != SS_OK) _exit(3);
            FILE *f = ss_results_open(&rd, "data.txt");
            if (!f) _exit(4);
            fprintf(f, "writer %d complete\n", i);
            if (fclose(f) != 0) _exit(5);
            _exit(ss_results_commit(&rd, NULL) == SS_OK ? 0 : 6);
        }
    }
    int bad = 0;
    for (int i = 0; i < 2 * pairs; i++) {
        int st = 0;
        waitpid(pids[i], &st, 0);
        if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) bad++;
    }
    SS_CHECK_EQ_INT("200 concurrent pairs of commits: failures", 0, bad);
    char parent[4200], data[4300];
    in_tmp(parent, sizeof parent, "conc");
    SS_CHECK_EQ_INT("concurrent commits: no partial left", 0, count_named(parent, ".partial-"));
    SS_CHECK_EQ_INT("concurrent commits: no old directory left", 0, count_named(parent, ".old-"));
    snprintf(data, sizeof data, "%s/data.txt", dir);
    char *b = ss_test_slurp(data, NULL);
    SS_CHECK("concurrent commits: the directory holds one complete result", b && strstr(b, "complete\n"));
    free(b);
    SS_CHECK("concurrent commits: marked", ss_results_is_marked(dir));
    /* through the CLI: 6 runs at once into one --out */
    char scen[4200];
    snprintf(scen, sizeof scen, "%s/scenarios/bb2_emergency_rise.yaml", src);
    pid_t cp[6];
    for (int i = 0; i < 6; i++) {
        cp[i] = fork();
        if (cp[i] == 0) {
            if (chdir(tmpdir) != 0) _exit(127);
            int fd = open("/dev/null", O_WRONLY);
            dup2(fd, 1);
            dup2(fd, 2);
            execl(bin, bin, "run", scen, "--duration", "0.2", "--quiet", "--no-plots", "--out", "conc/cli", (char *)NULL);
            _exit(127);
        }
    }
    bad = 0;
    for (int i = 0; i < 6; i++) {
        int st = 0;
        waitpid(cp[i], &st, 0);
        if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) bad++;
    }
    SS_CHECK_EQ_INT("6 concurrent CLI runs into one --out: failures", 0, bad);
    SS_CHECK_EQ_INT("concurrent CLI runs: no partial left", 0, count_named(parent, ".partial-"));
}

/* ---- (g) paths over the limit ---- */
static void test_long_path(void)
{
    char scen[4200], out[2000];
    snprintf(scen, sizeof scen, "%s/scenarios/bb2_emergency_rise.yaml", src);
    size_t n = 0;
    while (n + 3 < 1100) {
        memcpy(out + n, "dd/", 3);
        n += 3;
    }
    memcpy(out + n, "end", 4);
    const char *a[] = {"run", scen, "--duration", "0.2", "--quiet", "--no-plots", "--out", out, NULL};
    SS_CHECK_EQ_INT("--out over 1023 bytes: exit 2", 2, run(a));
    SS_CHECK("--out over 1023 bytes: the message names the limit", strstr(outbuf, "1023") != NULL);
    char p[4200];
    in_tmp(p, sizeof p, "dd");
    SS_CHECK("--out over 1023 bytes: nothing created", !exists(p));
    const char *c[] = {"compare", scen, "--engines", "ref", "--dt", "0.05", "--duration", "0.5", "--quiet",
                       "--out", out, NULL};
    SS_CHECK_EQ_INT("compare --out over 1023 bytes: exit 2", 2, run(c));
    SS_CHECK("compare --out over 1023 bytes: nothing created", !exists(p));
}

/* every PNG under dir complete (none half-written) */
static int pngs_complete(const char *dir, int *count)
{
    DIR *d = opendir(dir);
    if (!d) return 1;
    int ok = 1;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t l = strlen(e->d_name);
        if (l < 4 || strcmp(e->d_name + l - 4, ".png")) continue;
        char p[8200];
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        (*count)++;
        if (!ss_png_complete(p)) {
            fprintf(stderr, "incomplete PNG left: %s\n", p);
            ok = 0;
        }
    }
    closedir(d);
    return ok;
}

/* ---- (h) a full disk while plotting ---- */
static void test_disk_full(void)
{
    char scen[4200], d[4200];
    snprintf(scen, sizeof scen, "%s/scenarios/bb2_emergency_rise.yaml", src);
    /* the CSVs of 1 s fit in 60 kB, a PNG does not */
    fsize_limit = 60000;
    const char *a[] = {"run", scen, "--duration", "1", "--quiet", "--out", "full1", NULL};
    int rc = run(a);
    fsize_limit = 0;
    SS_CHECK_EQ_INT("file-size limit while plotting: exit 1", 1, rc);
    SS_CHECK("file-size limit while plotting: the message says the plots failed", strstr(outbuf, "plots") != NULL);
    in_tmp(d, sizeof d, "full1");
    int n = 0;
    SS_CHECK("file-size limit while plotting: no incomplete PNG left", pngs_complete(d, &n));
    /* compare the same way */
    fsize_limit = 60000;
    const char *c[] = {"compare", scen, "--engines", "ref", "--dt", "0.05", "--duration", "2", "--quiet", "--out",
                       "full2", NULL};
    rc = run(c);
    fsize_limit = 0;
    SS_CHECK_EQ_INT("file-size limit while plotting (compare): exit 1", 1, rc);
    in_tmp(d, sizeof d, "full2");
    SS_CHECK("file-size limit while plotting (compare): no incomplete PNG left", pngs_complete(d, &n));
    /* a real full disk: a 150 kB tmpfs, when we may mount one */
    char mnt[4200];
    in_tmp(mnt, sizeof mnt, "tmpfs");
    ss_mkdirs(mnt);
    if (mount("tmpfs", mnt, "tmpfs", 0, "size=150k") != 0) {
        printf("disk full: no tmpfs (%s); the file-size limit stood in for it\n", strerror(errno));
        return;
    }
    char out[4300];
    snprintf(out, sizeof out, "%s/r", mnt);
    const char *a2[] = {"run", scen, "--duration", "1", "--quiet", "--out", out, NULL};
    rc = run(a2);
    SS_CHECK_EQ_INT("tmpfs of 150 kB while plotting: exit 1", 1, rc);
    n = 0;
    SS_CHECK("tmpfs of 150 kB: no incomplete PNG left", pngs_complete(out, &n));
    printf("disk full on a 150 kB tmpfs: exit %d, %d complete PNG(s) kept\n", rc, n);
    umount2(mnt, MNT_DETACH);
}

int main(int argc, char **argv)
{
    const int setup = ss_test_cli_setup(argc, argv, &bin, src, sizeof src, tmpdir, sizeof tmpdir, "subsim_output_safety");
    if (setup) return setup;
    test_out_payloads();
    test_scenario_payloads();
    test_name_escape();
    test_refuse_foreign();
    test_stale();
    test_concurrent();
    test_long_path();
    test_disk_full();
    return ss_test_scratch_end(ss_test_finish("output_safety"), tmpdir);
}
