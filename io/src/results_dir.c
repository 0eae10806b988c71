/* The atomic results directory of a run (subsim_io/results.h): DIR.partial-PID, the marker
 * file, the swap into place; the CSV tables are in csv.c, the plots in plots.c. */
#define _GNU_SOURCE /* renameat2 (RENAME_EXCHANGE, RENAME_NOREPLACE) on Linux; nftw */
#include "subsim_io/results.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "subsim/base.h"

int ss_mkdirs(const char *path)
{
    char buf[SS_RESULTS_PATH_MAX + 1];
    size_t len = strlen(path);
    if (len == 0 || len > SS_RESULTS_PATH_MAX) {
        errno = ENAMETOOLONG;
        return -1;
    }
    memcpy(buf, path, len + 1);
    for (char *p = buf + 1; *p; p++) {
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
            *p = '/';
        }
    }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
    return 0;
}

static int rm_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb; (void)flag; (void)ftw;
    return remove(path);
}

static int rm_tree(const char *path)
{
    return nftw(path, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* dir/name into out; -1 (ENAMETOOLONG) when it does not fit. */
static int join(char *out, size_t n, const char *dir, const char *name)
{
    int k = snprintf(out, n, "%s/%s", dir, name);
    if (k < 0 || (size_t)k >= n) {
        errno = ENAMETOOLONG;
        return -1;
    }
    return 0;
}

int ss_results_is_marked(const char *dir)
{
    char p[SS_RESULTS_PATH_MAX + 64];
    struct stat st;
    if (join(p, sizeof p, dir, SS_RESULTS_MARKER) != 0) return 0;
    return lstat(p, &st) == 0 && S_ISREG(st.st_mode);
}

/* The directory part of path (without the last component) into out: "." when there is none. */
static void parent_of(const char *path, char *out, size_t n)
{
    const char *slash = strrchr(path, '/');
    if (!slash) snprintf(out, n, ".");
    else if (slash == path) snprintf(out, n, "/");
    else snprintf(out, n, "%.*s", (int)(slash - path), path);
}

/* 1 when the directory `real` (absolute, resolved) is the current directory or one of its
 * ancestors: replacing it would pull the ground from under the caller. */
static int holds_cwd(const char *real)
{
    char cwd[PATH_MAX];
    if (!getcwd(cwd, sizeof cwd)) return 0;
    size_t n = strlen(real);
    if (n == 1 && real[0] == '/') return 1;
    return strncmp(cwd, real, n) == 0 && (cwd[n] == '\0' || cwd[n] == '/');
}

/* 1 when the directory has no entry (nothing to lose by replacing it). */
static int dir_empty(const char *path)
{
    DIR *dp = opendir(path);
    if (!dp) return 0;
    struct dirent *e;
    int empty = 1;
    while (empty && (e = readdir(dp)) != NULL) empty = !strcmp(e->d_name, ".") || !strcmp(e->d_name, "..");
    closedir(dp);
    return empty;
}

ssStatus ss_results_check_target(const char *final_dir, unsigned flags, ssError *err)
{
    size_t len = strlen(final_dir);
    while (len > 1 && final_dir[len - 1] == '/') len--;
    if (len == 0) {
        return ss_error_set(err, SS_ERR_INVALID, "out", "%s", "the output directory name is empty");
    }
    if (len > SS_RESULTS_PATH_MAX) {
        return ss_error_set(err, SS_ERR_INVALID, "out", "the output directory name is %zu bytes long, over the limit of %d bytes: '%.60s...'", len,
                 SS_RESULTS_PATH_MAX, final_dir);
    }
    char d[SS_RESULTS_PATH_MAX + 1];
    memcpy(d, final_dir, len);
    d[len] = '\0';
    const char *leaf = strrchr(d, '/');
    leaf = leaf ? leaf + 1 : d;
    if (!strcmp(d, "/") || !strcmp(leaf, ".") || !strcmp(leaf, "..")) {
        return ss_error_set(err, SS_ERR_INVALID, "out", "'%s' cannot be a results directory: name the directory itself (e.g. '%s%sresults')", d,
                 strcmp(d, "/") ? d : "", strcmp(d, "/") ? "/" : "");
    }
    struct stat st;
    if (lstat(d, &st) != 0) {
        if (errno == ENOENT || errno == ENOTDIR) return SS_OK;
        return ss_error_set(err, SS_ERR_IO, "out", "cannot examine the output directory '%s': %s", d, strerror(errno));
    }
    if (S_ISDIR(st.st_mode)) {
        char real[PATH_MAX];
        if (realpath(d, real) && holds_cwd(real)) {
            return ss_error_set(err, SS_ERR_INVALID, "out", "'%s' is the current directory or one of its parents: it cannot be replaced by results", d);
        }
        if (ss_results_is_marked(d) || (flags & SS_RESULTS_REPLACE_ANY) || dir_empty(d)) return SS_OK;
        return ss_error_set(err, SS_ERR_INVALID, "out", "'%s' exists and is not a subsim results directory (it has no %s file): it is left as it is; "
                 "choose a new directory, or pass --force to replace it and everything in it", d, SS_RESULTS_MARKER);
    }
    if (flags & SS_RESULTS_REPLACE_ANY) return SS_OK;
    return ss_error_set(err, SS_ERR_INVALID, "out", "'%s' exists and is not a directory: it is left as it is; choose another name, or pass --force to "
             "replace it", d);
}

/* 1 when `name` is LEAF.partial-PID or LEAF.old-PID (with the PID into *pid). */
static int stale_name(const char *name, const char *leaf, long *pid)
{
    size_t ll = strlen(leaf);
    if (strncmp(name, leaf, ll)) return 0;
    const char *s = name + ll;
    if (!strncmp(s, ".partial-", 9)) s += 9;
    else if (!strncmp(s, ".old-", 5)) s += 5;
    else return 0;
    if (*s < '1' || *s > '9') return 0;
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (*end || errno || v <= 0) return 0;
    *pid = v;
    return 1;
}

int ss_results_clean_stale(const char *final_dir)
{
    char parent[SS_RESULTS_PATH_MAX + 1];
    parent_of(final_dir, parent, sizeof parent);
    const char *leaf = strrchr(final_dir, '/');
    leaf = leaf ? leaf + 1 : final_dir;
    if (!*leaf) return 0;
    DIR *dp = opendir(parent);
    if (!dp) return 0;
    int removed = 0;
    struct dirent *e;
    while ((e = readdir(dp)) != NULL) {
        long pid;
        if (!stale_name(e->d_name, leaf, &pid)) continue;
        /* only when that process is gone (EPERM: alive, someone else's) */
        if (pid == (long)getpid() || kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue;
        char p[SS_RESULTS_PATH_MAX + 300];
        if (join(p, sizeof p, parent, e->d_name) != 0) continue;
        if (rm_tree(p) == 0) removed++;
    }
    closedir(dp);
    return removed;
}

static int write_marker(const char *dir)
{
    char p[SS_RESULTS_PATH_MAX + 64];
    if (join(p, sizeof p, dir, SS_RESULTS_MARKER) != 0) return -1;
    FILE *f = fopen(p, "w");
    if (!f) return -1;
    fprintf(f, "This directory was written by subsim %d.%d.%d: a later run with the same --out replaces it whole.\n",
            SUBSIM_VERSION_MAJOR, SUBSIM_VERSION_MINOR, SUBSIM_VERSION_PATCH);
    return fclose(f) == 0 ? 0 : -1;
}

ssStatus ss_results_begin_flags(ssResultsDir *rd, const char *final_dir, unsigned flags, ssError *err)
{
    memset(rd, 0, sizeof *rd);
    const ssStatus cs = ss_results_check_target(final_dir, flags, err);
    if (cs != SS_OK) return cs;
    size_t len = strlen(final_dir);
    while (len > 1 && final_dir[len - 1] == '/') len--;
    memcpy(rd->final_dir, final_dir, len);
    rd->final_dir[len] = '\0';
    rd->flags = flags;
    int k = snprintf(rd->partial_dir, sizeof rd->partial_dir, "%s.partial-%ld", rd->final_dir, (long)getpid());
    if (k < 0 || (size_t)k >= sizeof rd->partial_dir) {
        return ss_error_set(err, SS_ERR_INVALID, "out", "the output directory name '%.60s...' is too long", final_dir);
    }
    char parent[SS_RESULTS_PATH_MAX + 1];
    parent_of(rd->final_dir, parent, sizeof parent);
    if (ss_mkdirs(parent) != 0) {
        return ss_error_set(err, SS_ERR_IO, "out", "cannot create the directory '%s': %s", parent, strerror(errno));
    }
    ss_results_clean_stale(rd->final_dir);
    struct stat st;
    if (lstat(rd->partial_dir, &st) == 0) rm_tree(rd->partial_dir);
    if (mkdir(rd->partial_dir, 0777) != 0 || write_marker(rd->partial_dir) != 0) {
        return ss_error_set(err, SS_ERR_IO, "out", "cannot create the output directory '%s': %s", rd->partial_dir, strerror(errno));
    }
    return SS_OK;
}

ssStatus ss_results_begin(ssResultsDir *rd, const char *final_dir, ssError *err)
{
    return ss_results_begin_flags(rd, final_dir, 0, err);
}

void ss_results_path(const ssResultsDir *rd, const char *name, char *out, size_t n)
{
    if (join(out, n, rd->partial_dir, name) != 0 && n > 0) out[0] = '\0';
}

FILE *ss_results_open(const ssResultsDir *rd, const char *name)
{
    char p[SS_RESULTS_PATH_MAX + 400];
    if (join(p, sizeof p, rd->partial_dir, name) != 0) return NULL;
    return fopen(p, "w");
}

/* Moves `from` onto `to`, replacing a directory there in one step (Linux: RENAME_EXCHANGE,
 * then the old one, now at `from`, is removed). Returns 0, or -1 with errno. */
static int swap_into_place(const char *from, const char *to, int *replaced)
{
    *replaced = 0;
#if defined(__linux__) && defined(RENAME_EXCHANGE)
    if (renameat2(AT_FDCWD, from, AT_FDCWD, to, RENAME_EXCHANGE) == 0) {
        *replaced = 1;
        return 0;
    }
    if (errno == ENOENT) return renameat2(AT_FDCWD, from, AT_FDCWD, to, RENAME_NOREPLACE);
    if (errno != EINVAL && errno != ENOSYS) return -1;
#endif
    /* elsewhere: move the old one aside, then the new one in */
    char old[SS_RESULTS_PATH_MAX + 64];
    snprintf(old, sizeof old, "%s.old-%ld", to, (long)getpid());
    struct stat st;
    if (lstat(to, &st) == 0) {
        if (rename(to, old) != 0) return -1;
        if (rename(from, to) != 0) {
            int e = errno;
            rename(old, to);
            errno = e;
            return -1;
        }
        if (rename(old, from) != 0) rm_tree(old);
        *replaced = 1;
        return 0;
    }
    return rename(from, to);
}

ssStatus ss_results_commit(ssResultsDir *rd, ssError *err)
{
    /* another process may commit into the same directory at the same time: each attempt checks
     * what is there now and swaps in one step; a lost race is simply retried */
    for (int attempt = 0; attempt < 50; attempt++) {
        struct stat st;
        if (lstat(rd->final_dir, &st) == 0 && !(rd->flags & SS_RESULTS_REPLACE_ANY) &&
            !(S_ISDIR(st.st_mode) && (ss_results_is_marked(rd->final_dir) || dir_empty(rd->final_dir)))) {
            return ss_error_set(err, SS_ERR_IO, "out", "'%s' appeared during the run and is not a subsim results directory: it is left as it "
                     "is; the results are in '%s'", rd->final_dir, rd->partial_dir);
        }
        int replaced = 0;
        if (swap_into_place(rd->partial_dir, rd->final_dir, &replaced) == 0) {
            if (replaced && rm_tree(rd->partial_dir) != 0 && errno != ENOENT) {
                return ss_error_set(err, SS_ERR_IO, "out", "the results are in '%s', but the previous ones, moved to '%s', could not be removed: "
                         "%s", rd->final_dir, rd->partial_dir, strerror(errno));
            }
            return SS_OK;
        }
        if (errno != EEXIST && errno != ENOTEMPTY && errno != ENOENT) break;
    }
    return ss_error_set(err, SS_ERR_IO, "out", "cannot move '%s' to '%s': %s", rd->partial_dir, rd->final_dir, strerror(errno));
}

void ss_results_abort(ssResultsDir *rd)
{
    rm_tree(rd->partial_dir);
}

int ss_results_dirname(const char *name, char *out, size_t n)
{
    if (n == 0) return -1;
    size_t j = 0;
    for (const unsigned char *p = (const unsigned char *)name; *p && j + 1 < n; p++) {
        unsigned c = *p;
        int ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                 c == '-' || (c == '.' && j > 0) || c >= 0x80;
        out[j++] = ok ? (char)c : '_';
    }
    out[j] = '\0';
    if (j == 0) snprintf(out, n, "scenario");
    /* a UTF-8 byte sequence cut at the end: drop its lead bytes */
    while (j > 0 && ((unsigned char)out[j - 1] & 0xC0) == 0xC0) out[--j] = '\0';
    return 0;
}
