/* The helpers of the tests that run programs and read what they wrote (POSIX; beside ss_test.h):
 * the whole of a file, a file written, a program started with its output captured in a file and
 * waited for, a scratch tree removed, the numbers of a CSV. Header-only (static inline): include
 * it in the test that uses it. */
#ifndef SS_TEST_PROC_H
#define SS_TEST_PROC_H

#include <dirent.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

/* The whole file at path (malloc'd, NUL-terminated; *len its size when len is not NULL), or
 * NULL when it cannot be read. */
static inline char *ss_test_slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        if (n + 4096 + 1 > cap) {
            char *nb = realloc(buf, cap *= 2);
            if (!nb) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
        }
        const size_t k = fread(buf + n, 1, cap - n - 1, f);
        if (k == 0) break;
        n += k;
    }
    fclose(f);
    if (!buf) return NULL;
    buf[n] = '\0';
    if (len) *len = n;
    return buf;
}

/* Writes text into the file at path (created or truncated); the test exits (status 1) when it
 * cannot: a scratch file a test needs. */
static inline void ss_test_write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f || fputs(text, f) < 0 || fclose(f) != 0) {
        fprintf(stderr, "cannot write %s\n", path);
        exit(1);
    }
}

/* Starts argv[0] (a path, or a name looked up in PATH) with argv (NULL-terminated) in directory
 * dir (NULL: this one), stdout and stderr into the file out_path (truncated; absolute, or
 * relative to dir), with RLIMIT_FSIZE fsize_limit bytes when > 0 (SIGXFSZ ignored: writes past it
 * fail with EFBIG, as on a full disk). The child's pid, or -1 when fork fails; a child that
 * cannot start exits with 127. */
static inline pid_t ss_test_spawn(const char *const *argv, const char *dir, const char *out_path, long fsize_limit)
{
    fflush(NULL);
    const pid_t pid = fork();
    if (pid == 0) {
        if (dir && chdir(dir) != 0) _exit(127);
        const int fd = open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0) _exit(127);
        dup2(fd, 1);
        dup2(fd, 2);
        close(fd);
        if (fsize_limit > 0) {
            struct rlimit rl = {(rlim_t)fsize_limit, (rlim_t)fsize_limit};
            signal(SIGXFSZ, SIG_IGN);
            setrlimit(RLIMIT_FSIZE, &rl);
        }
        execvp(argv[0], (char *const *)argv);
        _exit(127);
    }
    return pid;
}

/* Waits for pid: its exit code, 1000 + the signal when a signal ended it (never mistaken for an
 * exit code such as 130), -1 when pid is not a child. Then the file out_path into out (at most
 * cap - 1 bytes, NUL-terminated; "" when unreadable), unless out is NULL. */
static inline int ss_test_wait(pid_t pid, const char *out_path, char *out, size_t cap)
{
    int st = 0;
    if (pid < 0 || waitpid(pid, &st, 0) < 0) return -1;
    if (out && cap > 0) {
        out[0] = '\0';
        FILE *f = fopen(out_path, "rb");
        if (f) {
            const size_t k = fread(out, 1, cap - 1, f);
            out[k] = '\0';
            fclose(f);
        }
    }
    return WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? 1000 + WTERMSIG(st) : -1;
}

/* prog and then args (NULL-terminated; at most max - 2 of them) into argv[max], NULL-terminated */
static inline void ss_test_argv(const char *prog, const char *const *args, const char **argv, int max)
{
    int n = 0;
    argv[n++] = prog;
    for (int i = 0; args[i] && n < max - 1; i++) argv[n++] = args[i];
    argv[n] = NULL;
}

/* bin with args (NULL-terminated, at most SS_TEST_MAXARG of them) in directory dir, stdout and
 * stderr through the file out_path into out[cap], RLIMIT_FSIZE fsize_limit (0: none):
 * ss_test_wait's exit code */
#define SS_TEST_MAXARG 64
static inline int ss_test_run(const char *bin, const char *const *args, const char *dir, const char *out_path,
                              long fsize_limit, char *out, size_t cap)
{
    const char *argv[SS_TEST_MAXARG + 2];
    ss_test_argv(bin, args, argv, SS_TEST_MAXARG + 2);
    return ss_test_wait(ss_test_spawn(argv, dir, out_path, fsize_limit), out_path, out, cap);
}

/* Removes path and, when it is a directory, everything below it (links are not followed);
 * remove()'s result for path. */
static inline int ss_test_rm_tree(const char *path)
{
    DIR *d = opendir(path);
    if (d) {
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
            const size_t n = strlen(path) + strlen(e->d_name) + 2;
            char *p = malloc(n);
            if (!p) break;
            snprintf(p, n, "%s/%s", path, e->d_name);
            struct stat st;
            if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode)) ss_test_rm_tree(p);
            else remove(p);
            free(p);
        }
        closedir(d);
    }
    return remove(path);
}

/* A fresh scratch directory $TMPDIR/NAME_XXXXXX (/tmp without TMPDIR) into dir[n]: 0, or -1
 * (said on stderr) */
static inline int ss_test_scratch(char *dir, size_t n, const char *name)
{
    const char *base = getenv("TMPDIR");
    snprintf(dir, n, "%s/%s_XXXXXX", base && base[0] ? base : "/tmp", name);
    if (mkdtemp(dir)) return 0;
    perror("mkdtemp");
    return -1;
}

/* A test's end with its scratch directory: rc (ss_test_finish's) back; the directory removed
 * when the test passed, kept and named on stderr when it failed */
static inline int ss_test_scratch_end(int rc, const char *dir)
{
    if (rc == 0) ss_test_rm_tree(dir);
    else fprintf(stderr, "scratch directory kept: %s\n", dir);
    return rc;
}

/* The arguments of a CLI test run as `test SUBSIM_BINARY SOURCE_DIR`: *bin, the source directory
 * into src[src_n], a scratch directory NAME_XXXXXX (ss_test_scratch) into scratch[scratch_n].
 * 0, or the exit code for main: 2 (usage), 1 (no scratch directory). */
static inline int ss_test_cli_setup(int argc, char **argv, const char **bin, char *src, size_t src_n, char *scratch,
                                    size_t scratch_n, const char *name)
{
    if (argc < 3) {
        fprintf(stderr, "usage: %s SUBSIM_BINARY SOURCE_DIR\n", argv[0]);
        return 2;
    }
    *bin = argv[1];
    snprintf(src, src_n, "%s", argv[2]);
    return ss_test_scratch(scratch, scratch_n, name) == 0 ? 0 : 1;
}

/* The data rows of a CSV with a header line: each row's first ncols fields as numbers (a field
 * that is not one, e.g. a name, and a missing one: NAN), row-major in a malloc'd array of
 * *rows x ncols; NULL (*rows 0) when the file cannot be read. */
static inline double *ss_test_csv_numbers(const char *path, int ncols, long *rows)
{
    *rows = 0;
    char *text = ss_test_slurp(path, NULL);
    if (!text) return NULL;
    long cap = 1024, n = 0;
    double *v = malloc(sizeof(double) * (size_t)(cap * ncols));
    char *line = strchr(text, '\n'); /* past the header */
    while (v && line && *++line) {
        if (n >= cap) {
            double *nv = realloc(v, sizeof(double) * (size_t)((cap *= 2) * ncols));
            if (!nv) break;
            v = nv;
        }
        char *p = line;
        for (int k = 0; k < ncols; k++) {
            if (*p == '\n' || *p == '\r' || !*p) { /* the row has no more fields */
                v[n * ncols + k] = (double)NAN;
                continue;
            }
            char *end;
            const double x = strtod(p, &end);
            v[n * ncols + k] = end != p && (*end == ',' || *end == '\n' || *end == '\r' || !*end) ? x : (double)NAN;
            p = end + strcspn(end, ",\n");
            if (*p == ',') p++;
        }
        n++;
        line = strchr(line, '\n');
    }
    free(text);
    *rows = n;
    return v;
}

#endif
