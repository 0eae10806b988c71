/* Issue 7: malformed scenario files through the CLI, table-driven.
 * argv[1] is the subsim binary. For every case the file is written to a scratch directory, then
 *   subsim run FILE --out DIR --no-plots --quiet   and   subsim validate FILE
 * must each exit 2 with one message that names the file and line ("NAME.yaml:LINE:"), the key
 * path and the offending value (the substrings of the case), and the run must leave neither DIR
 * nor any DIR.partial-* behind. Categories: wrong types, unknown keys, duplicate keys, missing
 * required keys, empty file, binary junk, huge numbers, NaN/Inf, negative or zero sizes,
 * negative or zero masses, tanks overlapping, tanks outside the hull, grids too big for memory,
 * dt <= 0, dt larger than the duration; and the edges of issue 15.10: a subnormal number, an
 * anchor without an alias, a UTF-16 file, tank names that would break tanks.csv, a list longer
 * than SS_SCENARIO_MAX_ITEMS, a grid over SS_TANK_MAX_CELLS. With SUBSIM_TEST_SCALE=quick (under valgrind) only the
 * first case of each category also goes through validate. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <dirent.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ss_test.h"
#include "ss_test_proc.h"

#define HEAD "format: subsim-scenario/1\nname: t\n"
#define BOX_TANK "boat:\n  tanks:\n    - shape: box\n      size_m: [0.2, 0.2, 0.2]\n"

typedef struct Case {
    const char *category, *name;
    const char *text;  /* file contents */
    size_t len;        /* 0: strlen(text) */
    int line;          /* expected line of the message */
    const char *needles[3]; /* key path, value, ... (NULL-terminated) */
} Case;

static const char JUNK1[] = "\x7f" "ELF\x02\x01\x01\x00\x00\x00\x00\x00\x00\x00\x00\x00\x03\x00>\x00\x01";
/* a UTF-16LE file with its byte-order mark: "format: x\n" */
static const char UTF16[] = "\xff\xfe" "f\0o\0r\0m\0a\0t\0:\0 \0x\0\n\0";
#define ONES10 "1, 1, 1, 1, 1, 1, 1, 1, 1, 1, "
#define ONES100 ONES10 ONES10 ONES10 ONES10 ONES10 ONES10 ONES10 ONES10 ONES10 ONES10
#define ONES1000 ONES100 ONES100 ONES100 ONES100 ONES100 ONES100 ONES100 ONES100 ONES100 ONES100
static const char JUNK2[] = "format: subsim-scenario/1\nname: \xff\xfe\x00\x01zz\n";

static const Case CASES[] = {
    /* wrong types */
    {"wrong type", "wt_string", HEAD "run:\n  dt_s: abc\n", 0, 4, {"run.dt_s", "abc"}},
    {"wrong type", "wt_list", HEAD "boat:\n  hull:\n    length_m: [1, 2]\n", 0, 5, {"boat.hull.length_m", "a list of 2 items"}},
    {"wrong type", "wt_scalar_for_list", HEAD "boat:\n  tanks: 5\n", 0, 4, {"boat.tanks", "got 5"}},
    /* unknown keys */
    {"unknown key", "unknown_typo", HEAD "run:\n  duraton_s: 5\n", 0, 4, {"run.duraton_s", "unknown key"}},
    {"unknown key", "unknown_top", HEAD "colour: red\n", 0, 3, {"colour", "unknown key"}},
    /* duplicate keys */
    {"duplicate key", "dup_dt", HEAD "run:\n  dt_s: 0.01\n  dt_s: 0.02\n", 0, 5, {"run.dt_s", "duplicate key", "line 4"}},
    {"duplicate key", "dup_name", "format: subsim-scenario/1\nname: a\nname: b\n", 0, 3, {"name", "duplicate key", "line 2"}},
    /* missing required keys */
    {"missing required key", "missing_format", "name: t\n", 0, 1, {"format", "missing required key"}},
    {"missing required key", "missing_name", "format: subsim-scenario/1\n", 0, 1, {"name", "missing required key"}},
    {"missing required key", "missing_shape", HEAD "boat:\n  tanks:\n    - size_m: [0.2, 0.2, 0.2]\n      position_m: [0, 0, 0]\n", 0, 5,
     {"boat.tanks[0].shape", "missing required key"}},
    {"missing required key", "missing_position", HEAD BOX_TANK, 0, 5, {"boat.tanks[0].position_m", "missing required key"}},
    /* empty file */
    {"empty file", "empty", "", 0, 1, {"empty file"}},
    {"empty file", "empty_comments", "# nothing but a comment\n\n   \n", 0, 1, {"empty file"}},
    {"empty file", "empty_document", "---\n", 0, 2, {"expected a mapping", "null"}},
    /* binary junk */
    {"binary junk", "junk_elf", JUNK1, sizeof JUNK1 - 1, 1, {"not valid YAML text", "0x7f"}},
    {"binary junk", "junk_utf8", JUNK2, sizeof JUNK2 - 1, 2, {"not valid YAML text", "0xff"}},
    /* huge numbers */
    {"huge number", "huge_overflow", HEAD "run:\n  duration_s: 1e400\n", 0, 4, {"run.duration_s", "1e400"}},
    {"huge number", "huge_range", HEAD "boat:\n  hull:\n    length_m: 1e300\n", 0, 5, {"boat.hull.length_m", "1e300"}},
    {"huge number", "huge_integer", HEAD BOX_TANK "      position_m: [0, 0, 0]\n      grid: [99999999999999999999, 1, 1]\n", 0, 8,
     {"boat.tanks[0].grid[0]", "99999999999999999999"}},
    /* NaN / Inf */
    {"NaN/Inf", "nan_dt", HEAD "run:\n  dt_s: .nan\n", 0, 4, {"run.dt_s", ".nan"}},
    {"NaN/Inf", "inf_diameter", HEAD "boat:\n  hull:\n    diameter_m: .inf\n", 0, 5, {"boat.hull.diameter_m", ".inf"}},
    {"NaN/Inf", "ninf_position", HEAD "initial:\n  position_m: [0, 0, -.inf]\n", 0, 4, {"initial.position_m[2]", "-.inf"}},
    /* negative or zero sizes */
    {"negative or zero size", "size_zero", HEAD "boat:\n  tanks:\n    - shape: box\n      size_m: [0, 0.2, 0.2]\n      position_m: [0, 0, 0]\n", 0, 6,
     {"boat.tanks[0].size_m[0]", "got 0"}},
    {"negative or zero size", "radius_negative",
     HEAD "boat:\n  tanks:\n    - shape: cylinder\n      radius_m: -0.1\n      length_m: 0.3\n      position_m: [0, 0, 0]\n", 0, 6,
     {"boat.tanks[0].radius_m", "-0.1"}},
    {"negative or zero size", "hull_length_zero", HEAD "boat:\n  hull:\n    length_m: 0\n", 0, 5, {"boat.hull.length_m", "got 0"}},
    /* negative or zero masses */
    {"negative or zero mass", "dry_mass_zero", HEAD "boat:\n  dry:\n    mass_kg: 0\n", 0, 5, {"boat.dry.mass_kg", "got 0"}},
    {"negative or zero mass", "dry_mass_negative", HEAD "boat:\n  dry:\n    mass_kg: -5\n", 0, 5, {"boat.dry.mass_kg", "-5"}},
    {"negative or zero mass", "mass_end_negative",
     HEAD BOX_TANK "      position_m: [0, 0, 0]\n      schedule:\n        mass_end_kg: -1\n", 0, 9,
     {"boat.tanks[0].schedule.mass_end_kg", "-1"}},
    /* tanks overlapping */
    {"tanks overlapping", "overlap_boxes",
     HEAD BOX_TANK "      position_m: [0, 0, 0]\n    - shape: box\n      size_m: [0.2, 0.2, 0.2]\n      position_m: [0.1, 0, 0]\n", 0, 10,
     {"boat.tanks[1].position_m", "(0.100, 0.000, 0.000)", "overlaps"}},
    {"tanks overlapping", "overlap_cylinders",
     HEAD "boat:\n  tanks:\n    - shape: cylinder\n      radius_m: 0.1\n      length_m: 0.6\n      position_m: [0.5, 0, 0]\n"
          "    - shape: cylinder\n      radius_m: 0.1\n      length_m: 0.6\n      position_m: [0.8, 0.05, 0]\n", 0, 12,
     {"boat.tanks[1].position_m", "(0.800, 0.050, 0.000)", "overlaps"}},
    /* tanks outside the hull */
    {"tank outside the hull", "outside_below", HEAD BOX_TANK "      position_m: [0, 0, 5]\n", 0, 7,
     {"boat.tanks[0].position_m", "(0.000, 0.000, 5.000)", "not inside the pressure hull"}},
    {"tank outside the hull", "outside_aft", HEAD BOX_TANK "      position_m: [3, 0, 0]\n", 0, 7,
     {"boat.tanks[0].position_m", "(3.000, 0.000, 0.000)", "not inside the pressure hull"}},
    /* grids too big for memory */
    {"grid too big for memory", "grid_tank_huge", HEAD BOX_TANK "      position_m: [0, 0, 0]\n      grid: [10000, 10000, 10000]\n", 0, 8,
     {"boat.tanks[0].grid", "[10000, 10000, 10000]", "MiB"}},
    {"grid too big for memory", "grid_tank_columns", HEAD BOX_TANK "      position_m: [0, 0, 0]\n      grid: [10000, 10000, 50]\n", 0, 8,
     {"boat.tanks[0].grid", "[10000, 10000, 50]", "MiB"}},
    {"grid too big for memory", "grid_hull_and_tank",
     HEAD "boat:\n  hull:\n    grid: [4096, 4096, 4096]\n  tanks:\n    - shape: box\n      size_m: [0.2, 0.2, 0.2]\n"
          "      position_m: [0, 0, 0]\n      grid: [3000, 3000, 10]\n", 0, 10,
     {"boat.tanks[0].grid", "[3000, 3000, 10]", "together"}},
    /* dt <= 0 */
    {"dt <= 0", "dt_zero", HEAD "run:\n  dt_s: 0\n", 0, 4, {"run.dt_s", "got 0"}},
    {"dt <= 0", "dt_negative", HEAD "run:\n  dt_s: -0.001\n", 0, 4, {"run.dt_s", "-0.001"}},
    {"dt <= 0", "output_dt_zero", HEAD "run:\n  output_dt_s: 0\n", 0, 4, {"run.output_dt_s", "got 0"}},
    /* issue 15.10: the edges of the format */
    {"subnormal number", "dt_subnormal", HEAD "run:\n  dt_s: 1e-320\n", 0, 4, {"run.dt_s", "1e-320", "subnormal"}},
    {"anchor without alias", "anchor_only", HEAD "run: &r\n  dt_s: 0.01\n", 0, 3, {"anchor &r", "not supported"}},
    {"UTF-16 file", "utf16", UTF16, sizeof UTF16 - 1, 1, {"UTF-16", "FF FE", "UTF-8"}},
    {"tank name", "name_comma", HEAD BOX_TANK "      position_m: [0, 0, 0]\n      name: \"a,b\"\n", 0, 8,
     {"boat.tanks[0].name", "a,b", "a comma"}},
    {"tank name", "name_quote", HEAD BOX_TANK "      position_m: [0, 0, 0]\n      name: 'a\"b'\n", 0, 8,
     {"boat.tanks[0].name", "a\"b", "a double quote"}},
    {"tank name", "name_newline", HEAD BOX_TANK "      position_m: [0, 0, 0]\n      name: \"a\\nb\"\n", 0, 8,
     {"boat.tanks[0].name", "a\\x0ab", "control character"}},
    {"long list", "flow_1101_items", HEAD "description: [" ONES1000 ONES100 "1]\n", 0, 3, {"more than 1024 items"}},
    {"grid over the build bound", "grid_2000_cubed", HEAD BOX_TANK "      position_m: [0, 0, 0]\n      grid: [2000, 2000, 2000]\n",
     0, 8, {"boat.tanks[0].grid", "[2000, 2000, 2000]", "2^30"}},
    {"grid over the build bound", "floes_grid_256", HEAD "bodies:\n  floes:\n    count: 64\n    grid: 256\n"
     "    spacing_m: [0, 2, 0]\n", 0, 6, {"bodies.floes.grid", "1.074e+09 cells", "SS_SCENE_MAX_CELLS"}},
    /* dt larger than the duration */
    {"dt > duration", "dt_over_duration", HEAD "run:\n  duration_s: 1\n  dt_s: 5\n", 0, 5,
     {"run.dt_s", "time step 5 s", "larger than the duration of the run, 1 s"}},
    {"dt > duration", "dt_over_duration_order", HEAD "run:\n  dt_s: 2\n  duration_s: 1.5\n", 0, 4,
     {"run.dt_s", "time step 2 s", "larger than the duration of the run, 1.5 s"}},
};

static const char *bin;
static char tmp[256];
static char out[65536];

/* Runs subsim with the arguments (NULL-terminated) in tmp, output to tmp/out.txt -> out. */
static int run(const char *const *args)
{
    char p[512];
    snprintf(p, sizeof p, "%s/out.txt", tmp);
    return ss_test_run(bin, args, tmp, p, 0, out, sizeof out);
}

/* Entries of tmp whose name starts with prefix. */
static int count_prefix(const char *prefix)
{
    int k = 0;
    DIR *d = opendir(tmp);
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL)
        if (!strncmp(e->d_name, prefix, strlen(prefix))) k++;
    if (d) closedir(d);
    return k;
}

static void expect_message(const Case *c, const char *what, const char *file)
{
    const int before = ss_test_failures;
    char want[128];
    snprintf(want, sizeof want, "%s:%d:", file, c->line);
    char label[256];
    snprintf(label, sizeof label, "%s (%s): %s names the file and line '%s'", c->name, c->category, what, want);
    SS_CHECK(label, strstr(out, want) != NULL);
    for (int i = 0; i < 3 && c->needles[i]; i++) {
        snprintf(label, sizeof label, "%s (%s): %s names '%s'", c->name, c->category, what, c->needles[i]);
        SS_CHECK(label, strstr(out, c->needles[i]) != NULL);
    }
    if (ss_test_failures != before) fprintf(stderr, "  message of subsim %s was: %s", what, out);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_robust_input PATH-TO-subsim\n");
        return 2;
    }
    static char abs_bin[4096];
    bin = realpath(argv[1], abs_bin) ? abs_bin : argv[1]; /* the runs chdir to the scratch dir */
    if (ss_test_scratch(tmp, sizeof tmp, "test_robust_input") != 0) return 1;
    const int ncases = (int)(sizeof CASES / sizeof CASES[0]);
    int categories = 0;
    for (int i = 0; i < ncases; i++) {
        const Case *c = &CASES[i];
        if (i == 0 || strcmp(c->category, CASES[i - 1].category)) categories++;
        char file[64], path[512], dir[64], partial[80];
        snprintf(file, sizeof file, "%s.yaml", c->name);
        snprintf(path, sizeof path, "%s/%s", tmp, file);
        snprintf(dir, sizeof dir, "out_%s", c->name);
        snprintf(partial, sizeof partial, "%s.partial-", dir);
        FILE *f = fopen(path, "wb");
        if (!f) {
            perror(path);
            return 1;
        }
        size_t len = c->len ? c->len : strlen(c->text);
        if (fwrite(c->text, 1, len, f) != len || fclose(f) != 0) {
            perror(path);
            return 1;
        }
        const char *run_args[] = {"run", file, "--out", dir, "--no-plots", "--quiet", NULL};
        char label[256];
        snprintf(label, sizeof label, "%s (%s): subsim run exit code", c->name, c->category);
        SS_CHECK_EQ_INT(label, 2, run(run_args));
        expect_message(c, "run", file);
        snprintf(label, sizeof label, "%s (%s): no output directory %s", c->name, c->category, dir);
        SS_CHECK(label, count_prefix(dir) == 0);
        snprintf(label, sizeof label, "%s (%s): no %s*", c->name, c->category, partial);
        SS_CHECK(label, count_prefix(partial) == 0);

        /* quick (the suite under valgrind): validate the first case of each category only */
        const int first_of_category = i == 0 || strcmp(c->category, CASES[i - 1].category) != 0;
        if (ss_test_quick() && !first_of_category) continue;
        const char *val_args[] = {"validate", file, NULL};
        snprintf(label, sizeof label, "%s (%s): subsim validate exit code", c->name, c->category);
        SS_CHECK_EQ_INT(label, 2, run(val_args));
        expect_message(c, "validate", file);
    }
    printf("test_robust_input: %d cases in %d categories, each through subsim run and subsim validate\n", ncases,
           categories);
    return ss_test_scratch_end(ss_test_finish("robust_input"), tmp);
}
