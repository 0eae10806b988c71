/* Executing a sweep: the results directory (DIR.partial, renamed when complete; reused with
 * --resume), one run (resolve, hash, reuse or run, record), local workers (one thread, or N
 * forked processes, each a socket pair to the coordinator), MPI ranks, the progress display. */
#define _XOPEN_SOURCE 700
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <inttypes.h>
#include <math.h>
#include <poll.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include "sweep_internal.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- files ---------------------------------------------------------------------------------- */

static int rm_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(path);
}

static int rm_tree(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0) return 0;
    return nftw(path, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static int mkdirs(const char *path)
{
    char b[SW_PATH + 64];
    if (strlen(path) >= sizeof b) return -1;
    snprintf(b, sizeof b, "%s", path);
    for (char *p = b + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(b, 0777) != 0 && errno != EEXIST) return -1;
            *p = '/';
        }
    return mkdir(b, 0777) != 0 && errno != EEXIST ? -1 : 0;
}

static int is_dir(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

static int write_file_atomic(const char *path, const char *text)
{
    char tmp[SW_PATH + 80];
    snprintf(tmp, sizeof tmp, "%s.tmp-%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f) return -1;
    int bad = fputs(text, f) < 0 || fputc('\n', f) == EOF;
    if (fclose(f) != 0 || bad || rename(tmp, path) != 0) {
        remove(tmp);
        return -1;
    }
    return 0;
}

static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 8192, n = 0;
    char *b = malloc(cap + 1);
    while (b) {
        size_t r = fread(b + n, 1, cap - n, f);
        n += r;
        if (n < cap) break;
        if (cap > (1u << 24)) {
            free(b);
            b = NULL;
            break;
        }
        char *nb = realloc(b, cap * 2 + 1);
        if (!nb) {
            free(b);
            b = NULL;
            break;
        }
        b = nb;
        cap *= 2;
    }
    fclose(f);
    if (b) b[n] = '\0';
    return b;
}

/* Copies (hard link, else byte copy) every file of src into dst (one level of directories). */
static int copy_tree(const char *src, const char *dst, int depth)
{
    DIR *d = opendir(src);
    if (!d) return -1;
    if (mkdirs(dst) != 0) {
        closedir(d);
        return -1;
    }
    struct dirent *e;
    int rc = 0;
    while (rc == 0 && (e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        char s[SW_PATH + 300], t[SW_PATH + 300];
        snprintf(s, sizeof s, "%s/%s", src, e->d_name);
        snprintf(t, sizeof t, "%s/%s", dst, e->d_name);
        if (is_dir(s)) {
            if (depth > 0) rc = copy_tree(s, t, depth - 1);
            continue;
        }
        if (link(s, t) == 0) continue;
        FILE *in = fopen(s, "rb"), *out = in ? fopen(t, "wb") : NULL;
        char buf[65536];
        size_t k;
        while (in && out && (k = fread(buf, 1, sizeof buf, in)) > 0)
            if (fwrite(buf, 1, k, out) != k) rc = -1;
        if (!in || !out) rc = -1;
        if (in) fclose(in);
        if (out && fclose(out) != 0) rc = -1;
    }
    closedir(d);
    return rc;
}

/* Removes the leftovers of runs in flight when a sweep was killed: runs/NNNN.partial-PID,
 * runs/NNNN.old-PID and record temporaries. */
static void clean_runs(const char *runs)
{
    DIR *d = opendir(runs);
    if (!d) return;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".partial-") || strstr(e->d_name, ".old-")) {
            char p[SW_PATH + 300];
            snprintf(p, sizeof p, "%s/%s", runs, e->d_name);
            rm_tree(p);
        }
    closedir(d);
}

typedef struct Dirs {
    char final_dir[SW_PATH], partial[SW_PATH + 16], runs[SW_PATH + 32];
    int width;
} Dirs;

static int prepare_dirs(const ssSweep *sw, const ssSweepExecOptions *o, Dirs *d, char *msg, size_t mn)
{
    size_t l = strlen(o->out_dir);
    while (l > 1 && o->out_dir[l - 1] == '/') l--;
    if (l == 0 || l >= sizeof d->final_dir - 1) {
        snprintf(msg, mn, "--out: '%s' is empty or too long", o->out_dir);
        return 2;
    }
    snprintf(d->final_dir, sizeof d->final_dir, "%.*s", (int)l, o->out_dir);
    snprintf(d->partial, sizeof d->partial, "%s.partial", d->final_dir);
    snprintf(d->runs, sizeof d->runs, "%s/runs", d->partial);
    d->width = 4;
    for (int n = sw->nruns - 1; n >= 10000; n /= 10) d->width++;
    if (!o->resume) {
        if (rm_tree(d->partial) != 0) {
            snprintf(msg, mn, "cannot remove the old '%s': %s", d->partial, strerror(errno));
            return 1;
        }
    } else if (!is_dir(d->partial) && is_dir(d->final_dir)) {
        char fr[SW_PATH + 16];
        snprintf(fr, sizeof fr, "%s/runs", d->final_dir);
        if (is_dir(fr) && copy_tree(fr, d->runs, 1) != 0) {
            snprintf(msg, mn, "cannot copy the runs of '%s' into '%s' to resume: %s", d->final_dir, d->partial, strerror(errno));
            return 1;
        }
    }
    if (mkdirs(d->runs) != 0) {
        snprintf(msg, mn, "cannot create the output directory '%s': %s", d->runs, strerror(errno));
        return 1;
    }
    clean_runs(d->runs);
    return 0;
}

static int commit_dir(const Dirs *d, char *msg, size_t mn)
{
    char old[SW_PATH + 32];
    old[0] = '\0';
    if (is_dir(d->final_dir)) {
        snprintf(old, sizeof old, "%s.old-%ld", d->final_dir, (long)getpid());
        if (rename(d->final_dir, old) != 0) {
            snprintf(msg, mn, "cannot move the previous results '%s' aside: %s", d->final_dir, strerror(errno));
            return -1;
        }
    }
    if (rename(d->partial, d->final_dir) != 0) {
        snprintf(msg, mn, "cannot move '%s' to '%s': %s", d->partial, d->final_dir, strerror(errno));
        if (old[0]) rename(old, d->final_dir);
        return -1;
    }
    if (old[0]) rm_tree(old);
    return 0;
}

/* ---- one run -------------------------------------------------------------------------------- */

typedef struct Job {
    const ssSweep *sw;
    const ssSweepExecOptions *o;
    const Dirs *d;
    ssScenario *sc; /* scratch, one per worker */
} Job;

#define SW_INTERRUPTED 3

/* Resolves, reuses (--resume) or runs run r and writes its record; returns the record text
 * (malloc'ed; the coordinator's message), with "interrupted" when the run was stopped. */
static char *do_case(Job *j, int r)
{
    const ssSweep *sw = j->sw;
    char engine[32], integ[64], msg[1024], run_dir[SW_PATH + 64], rec_path[SW_PATH + 80];
    uint64_t h;
    SwResult res;
    memset(&res, 0, sizeof res);
    msg[0] = '\0';
    snprintf(run_dir, sizeof run_dir, "%s/%0*d", j->d->runs, j->d->width, r);
    snprintf(rec_path, sizeof rec_path, "%s/run.json", run_dir);
    ssStatus rs = sw_resolve(sw, r, j->sc, engine, sizeof engine, integ, sizeof integ, &h, msg, sizeof msg);
    snprintf(res.hash, sizeof res.hash, "%016" PRIx64, h);
    if (j->o->resume) {
        char *t = read_text(rec_path);
        SwResult old;
        int orun;
        if (t && sw_record_parse(t, &orun, &old) == 0) {
            char sp[SW_PATH + 96];
            snprintf(sp, sizeof sp, "%s/summary.json", run_dir);
            if (orun == r && !strcmp(old.hash, res.hash) && (old.status == 2 || access(sp, F_OK) == 0)) {
                free(t);
                old.reused = 1;
                char *out = sw_record_dump(r, &old);
                sw_result_free(&old);
                return out;
            }
            sw_result_free(&old);
        }
        free(t);
    }
    rm_tree(run_dir);
    res.m = calloc(1, sizeof *res.m);
    if (!res.m) return NULL;
    double t0 = now_s();
    if (rs != SS_OK) {
        res.status = 2;
        res.message = strdup(msg);
    } else {
        ssSweepCase c = {r, j->sc, engine, integ[0] ? integ : NULL, run_dir, j->o->keep_trajectories};
        ssError err;
        memset(&err, 0, sizeof err);
        ssStatus st = j->o->run(j->o->user, &c, res.m, &err);
        if (st == SS_ERR_UNSUPPORTED) {
            sw_result_free(&res);
            char *out = malloc(64);
            if (out) snprintf(out, 64, "{\"run\": %d, \"interrupted\": true}", r);
            return out;
        }
        res.status = st == SS_OK ? 0 : st == SS_ERR_INVALID ? 2 : 1;
        if (st != SS_OK) res.message = strdup(err.message[0] ? err.message : "the run failed");
    }
    res.wall_s = now_s() - t0;
    char *out = sw_record_dump(r, &res);
    if (out && (mkdirs(run_dir) != 0 || write_file_atomic(rec_path, out) != 0)) {
        free(res.message);
        res.status = 1;
        res.message = strdup("cannot write run.json (the record of the run)");
        free(out);
        out = sw_record_dump(r, &res);
    }
    sw_result_free(&res);
    return out;
}

/* ---- local workers: a socket pair each; messages are a 4-byte length and the text ---------- */

static int send_all(int fd, const void *p, size_t n)
{
    const char *b = p;
    while (n > 0) {
        ssize_t k = send(fd, b, n, MSG_NOSIGNAL);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) return -1;
        b += k;
        n -= (size_t)k;
    }
    return 0;
}

static int recv_all(int fd, void *p, size_t n)
{
    char *b = p;
    while (n > 0) {
        ssize_t k = recv(fd, b, n, 0);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) return -1;
        b += k;
        n -= (size_t)k;
    }
    return 0;
}

static int send_msg(int fd, const char *text)
{
    uint32_t n = (uint32_t)strlen(text);
    return send_all(fd, &n, sizeof n) == 0 && send_all(fd, text, n) == 0 ? 0 : -1;
}

static char *recv_msg(int fd)
{
    uint32_t n;
    if (recv_all(fd, &n, sizeof n) != 0 || n > (1u << 24)) return NULL;
    char *t = malloc((size_t)n + 1);
    if (!t) return NULL;
    if (recv_all(fd, t, n) != 0) {
        free(t);
        return NULL;
    }
    t[n] = '\0';
    return t;
}

typedef struct Slot {
    int fd;         /* the coordinator's end */
    int wfd;        /* the worker's end (thread) */
    pid_t pid;      /* process worker, or 0 */
    pthread_t th;
    int thread;
    int run;        /* the run in flight, -1 idle */
    int alive;
    Job job;
} Slot;

/* The worker: runs the indices it is sent until -1 or the end of the connection. */
static void worker_loop(Job *j, int fd)
{
    for (;;) {
        int32_t r;
        if (recv_all(fd, &r, sizeof r) != 0 || r < 0) break;
        char *t = do_case(j, r);
        int bad = !t || send_msg(fd, t) != 0;
        free(t);
        if (bad) break;
    }
}

static void *thread_main(void *arg)
{
    Slot *s = arg;
    worker_loop(&s->job, s->wfd);
    return NULL;
}

static int start_slots(Slot *slots, int n, int threads, const Job *tmpl, char *msg, size_t mn)
{
    for (int i = 0; i < n; i++) {
        Slot *s = &slots[i];
        int sv[2];
        if (socketpair(AF_UNIX, SOCK_STREAM, 0, sv) != 0) {
            snprintf(msg, mn, "cannot create a worker connection: %s", strerror(errno));
            return -1;
        }
        s->job = *tmpl;
        s->job.sc = malloc(sizeof *s->job.sc);
        s->run = -1;
        s->fd = sv[0];
        s->wfd = sv[1];
        if (!s->job.sc) {
            close(sv[0]);
            close(sv[1]);
            snprintf(msg, mn, "out of memory");
            return -1;
        }
        s->thread = threads;
        if (threads) {
            if (pthread_create(&s->th, NULL, thread_main, s) != 0) {
                snprintf(msg, mn, "cannot start the worker thread");
                close(sv[0]);
                close(sv[1]);
                free(s->job.sc);
                return -1;
            }
            s->alive = 1;
            continue;
        }
        fflush(NULL);
        pid_t pid = fork();
        if (pid < 0) {
            snprintf(msg, mn, "cannot start worker process %d: %s", i + 1, strerror(errno));
            close(sv[0]);
            close(sv[1]);
            free(s->job.sc);
            return -1;
        }
        if (pid == 0) {
#ifdef __linux__
            prctl(PR_SET_PDEATHSIG, SIGKILL); /* the coordinator killed: its workers go too */
#endif
            for (int k = 0; k <= i; k++) close(slots[k].fd);
            worker_loop(&s->job, sv[1]);
            free(s->job.sc);
            _exit(0);
        }
        close(sv[1]);
        s->wfd = -1;
        s->pid = pid;
        s->alive = 1;
    }
    return 0;
}

static void stop_slot(Slot *s)
{
    if (!s->alive) return;
    int32_t stop = -1;
    send_all(s->fd, &stop, sizeof stop);
    close(s->fd);
    if (s->thread) {
        pthread_join(s->th, NULL);
        close(s->wfd);
    } else {
        int st;
        while (waitpid(s->pid, &st, 0) < 0 && errno == EINTR) {
        }
    }
    free(s->job.sc);
    s->alive = 0;
}

/* ---- progress ------------------------------------------------------------------------------- */

typedef struct Progress {
    int total, done, failed, reused, last_decile, tty, quiet, drawn;
    double t0;
} Progress;

static void fmt_time(double s, char *b, size_t n)
{
    if (!isfinite(s) || s < 0) snprintf(b, n, "?");
    else if (s < 60) snprintf(b, n, "%.0fs", s);
    else if (s < 3600) snprintf(b, n, "%dm%02ds", (int)(s / 60), (int)fmod(s, 60));
    else snprintf(b, n, "%dh%02dm", (int)(s / 3600), (int)fmod(s / 60, 60));
}

static void progress(Progress *p, int final)
{
    if (p->quiet) return;
    double el = now_s() - p->t0;
    int exec = p->done - p->reused;
    double eta = exec > 0 ? el / exec * (p->total - p->done) : (double)NAN;
    char e[32], t[32];
    fmt_time(eta, e, sizeof e);
    fmt_time(el, t, sizeof t);
    if (p->tty) {
        char bar[31];
        int k = p->total ? (int)(30.0 * p->done / p->total) : 30;
        for (int i = 0; i < 30; i++) bar[i] = i < k ? '#' : '.';
        bar[30] = '\0';
        fprintf(stderr, "\r  [%s] %d/%d runs, %d failed, %s elapsed, ETA %s \033[K", bar, p->done, p->total, p->failed, t,
                final ? "0s" : e);
        if (final) fputc('\n', stderr);
        p->drawn = 1;
        fflush(stderr);
        return;
    }
    int dec = p->total ? (int)(10.0 * p->done / p->total) : 10;
    if (dec > p->last_decile || final) {
        if (dec == p->last_decile && final) return;
        p->last_decile = dec;
        fprintf(stderr, "subsim sweep: %d/%d runs (%d %%), %d failed, %s elapsed, ETA %s\n", p->done, p->total,
                p->total ? 100 * p->done / p->total : 100, p->failed, t, e);
    }
}

/* ---- the coordinator -------------------------------------------------------------------------- */

typedef struct Coord {
    const ssSweep *sw;
    SwResult *res;
    int next, recorded, interrupted;
    Progress pg;
    double writer_s;
    ssSweepStats *stats;
} Coord;

/* Records one worker message; the run it was for (-1 if none). */
static int record(Coord *c, const char *text)
{
    double t0 = now_s();
    int run = -1;
    SwResult r;
    if (!text || !text[0]) return -1;
    if (strstr(text, "\"interrupted\": true")) {
        c->interrupted = 1;
        return -1;
    }
    if (sw_record_parse(text, &run, &r) != 0 || run < 0 || run >= c->sw->nruns) {
        c->writer_s += now_s() - t0;
        return -1;
    }
    if (!c->res[run].done) {
        c->res[run] = r;
        c->res[run].done = 1;
        c->recorded++;
        c->pg.done++;
        if (r.status != 0) c->pg.failed++;
        if (r.reused) c->pg.reused++;
        c->stats->ok += r.status == 0;
        c->stats->failed += r.status == 1;
        c->stats->bad_input += r.status == 2;
        c->stats->reused += r.reused;
        if (!r.reused) {
            c->stats->executed++;
            c->stats->run_wall_s += r.wall_s;
        }
    } else {
        sw_result_free(&r);
    }
    c->writer_s += now_s() - t0;
    return run;
}

static int next_task(Coord *c, volatile sig_atomic_t *stop)
{
    if (c->interrupted || (stop && *stop)) {
        c->interrupted = 1;
        return -1;
    }
    return c->next < c->sw->nruns ? c->next++ : -1;
}

static void give(Slot *s, int run)
{
    int32_t r = run;
    s->run = run;
    if (send_all(s->fd, &r, sizeof r) != 0) s->run = -2;
}

/* The main loop: local slots over poll(), MPI requests in between. */
static void coordinate(Coord *c, Slot *slots, int ns, const ssSweepComm *comm, const ssSweepExecOptions *o)
{
    int ranks_open = comm->mpi ? comm->size - 1 : 0;
    for (int i = 0; i < ns; i++) give(&slots[i], next_task(c, o->stop));
    double last_draw = 0;
    for (;;) {
        int busy = 0;
        for (int i = 0; i < ns; i++) busy += slots[i].alive && slots[i].run >= 0;
        if (busy == 0 && ranks_open == 0) break;
        struct pollfd pf[256];
        int np = 0, map[256];
        for (int i = 0; i < ns && np < 256; i++)
            if (slots[i].alive && slots[i].run >= 0) {
                pf[np].fd = slots[i].fd;
                pf[np].events = POLLIN;
                map[np++] = i;
            }
        int k = poll(pf, (nfds_t)np, comm->mpi ? 1 : 250);
        for (int q = 0; k > 0 && q < np; q++) {
            if (!(pf[q].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            Slot *s = &slots[map[q]];
            char *t = recv_msg(s->fd);
            if (!t) { /* the worker died: its run is a failed row */
                char m[200];
                snprintf(m, sizeof m, "{\"run\": %d, \"hash\": \"\", \"status\": \"failed\", \"message\": "
                                      "\"the worker process died during the run\", \"metrics\": {}}", s->run);
                record(c, m);
                s->alive = 0;
                close(s->fd);
                if (s->pid > 0) waitpid(s->pid, NULL, 0);
                free(s->job.sc);
                continue;
            }
            record(c, t);
            free(t);
            give(s, next_task(c, o->stop));
        }
        if (comm->mpi) {
            int src;
            char *t;
            while (ranks_open > 0 && sw_mpi_poll_request(comm, &src, &t) == 1) {
                record(c, t);
                free(t);
                int r = next_task(c, o->stop);
                sw_mpi_reply(comm, src, r);
                if (r < 0) ranks_open--;
            }
        }
        if (o->stop && *o->stop) c->interrupted = 1;
        double w = now_s();
        if (c->pg.tty ? w - last_draw > 0.2 : 1) {
            last_draw = w;
            progress(&c->pg, 0);
        }
    }
}

static int execute(const ssSweep *sw, const ssSweepComm *comm, const ssSweepExecOptions *o, ssSweepStats *stats,
                   char *msg, size_t mn)
{
    double t_start = now_s();
    memset(stats, 0, sizeof *stats);
    stats->runs = sw->nruns;
    msg[0] = '\0';
    Dirs d;
    int rc = 0;
    if (comm->rank == 0) rc = prepare_dirs(sw, o, &d, msg, mn);
    else {
        /* the same names; rank 0 made the directories */
        size_t l = strlen(o->out_dir);
        while (l > 1 && o->out_dir[l - 1] == '/') l--;
        snprintf(d.final_dir, sizeof d.final_dir, "%.*s", (int)l, o->out_dir);
        snprintf(d.partial, sizeof d.partial, "%s.partial", d.final_dir);
        snprintf(d.runs, sizeof d.runs, "%s/runs", d.partial);
        d.width = 4;
        for (int n = sw->nruns - 1; n >= 10000; n /= 10) d.width++;
    }
    rc = ss_sweep_comm_agree(comm, -rc) == 0 ? 0 : (rc ? rc : 1);
    if (rc != 0) {
        if (comm->rank != 0) snprintf(msg, mn, "rank 0 could not prepare the output directory");
        return rc;
    }
    Job tmpl = {sw, o, &d, NULL};
    if (comm->rank != 0) { /* an MPI worker */
        tmpl.sc = malloc(sizeof *tmpl.sc);
        if (!tmpl.sc) return 1;
        char *rec = NULL;
        for (;;) {
            int run;
            if (sw_mpi_worker_exchange(comm, rec ? rec : "", &run) != 0) break;
            free(rec);
            rec = NULL;
            if (run < 0) break;
            rec = do_case(&tmpl, run);
        }
        free(rec);
        free(tmpl.sc);
        ss_sweep_comm_agree(comm, 0);
        return 0;
    }
    Coord c;
    memset(&c, 0, sizeof c);
    c.sw = sw;
    c.stats = stats;
    c.res = calloc((size_t)sw->nruns, sizeof *c.res);
    int ns = comm->mpi && comm->size > 1 ? 1 : (o->jobs < 1 ? 1 : o->jobs);
    if (ns > 256) ns = 256;
    Slot *slots = calloc((size_t)ns, sizeof *slots);
    if (!c.res || !slots) {
        free(c.res);
        free(slots);
        snprintf(msg, mn, "out of memory");
        return 1;
    }
    c.pg.total = sw->nruns;
    c.pg.tty = o->progress_tty;
    c.pg.quiet = o->quiet;
    c.pg.t0 = now_s();
    c.pg.last_decile = 0;
    /* one local worker is a thread of this process (the run path is called from one thread at a
     * time); more are forked processes: engines such as ODE keep process-wide state (dInitODE2). */
    int threads = ns == 1;
    if (start_slots(slots, ns, threads, &tmpl, msg, mn) != 0) {
        for (int i = 0; i < ns; i++) stop_slot(&slots[i]);
        free(slots);
        free(c.res);
        return 1;
    }
    coordinate(&c, slots, ns, comm, o);
    for (int i = 0; i < ns; i++) stop_slot(&slots[i]);
    free(slots);
    ss_sweep_comm_agree(comm, 0);
    if (!c.interrupted) progress(&c.pg, 1);
    else if (c.pg.tty && c.pg.drawn && !o->quiet) fputc('\n', stderr);
    if (c.interrupted || c.recorded < sw->nruns) {
        snprintf(msg, mn, "interrupted after %d of %d runs; the finished runs are in %s (subsim sweep ... --resume goes on)",
                 c.recorded, sw->nruns, d.partial);
        rc = 130;
    } else {
        double t0 = now_s(), rec_s = c.writer_s;
        if (sw_write_outputs(sw, c.res, d.partial, o->plots, o->quiet, msg, mn) != 0) rc = 1;
        double t1 = now_s();
        c.writer_s += t1 - t0;
        /* the machine-dependent figures of this execution (bench sweep reads them) */
        char tp[SW_PATH + 40], tj[600];
        snprintf(tp, sizeof tp, "%s/timing.json", d.partial);
        snprintf(tj, sizeof tj,
                 "{\"runs\": %d, \"executed\": %d, \"reused\": %d, \"ranks\": %d, \"local_workers\": %d, "
                 "\"wall_s\": %.6f, \"run_wall_s\": %.6f, \"record_s\": %.6f, \"final_write_s\": %.6f}",
                 sw->nruns, stats->executed, stats->reused, comm->size, ns, t1 - t_start, stats->run_wall_s, rec_s, t1 - t0);
        if (rc == 0 && write_file_atomic(tp, tj) != 0) {
            snprintf(msg, mn, "cannot write %s", tp);
            rc = 1;
        }
        if (rc == 0 && commit_dir(&d, msg, mn) != 0) rc = 1;
    }
    for (int r = 0; r < sw->nruns; r++) sw_result_free(&c.res[r]);
    free(c.res);
    stats->writer_s = c.writer_s;
    stats->wall_s = now_s() - t_start;
    return rc;
}

ssStatus ss_sweep_execute(const ssSweep *sw, const ssSweepComm *comm, const ssSweepExecOptions *o, ssSweepStats *stats,
                          ssError *err)
{
    char msg[1200] = "";
    const int rc = execute(sw, comm, o, stats, msg, sizeof msg);
    if (rc == 0) return SS_OK;
    const ssStatus st = rc == 2 ? SS_ERR_INVALID : rc == 130 ? SS_ERR_INTERRUPTED : SS_ERR_IO;
    return ss_error_set(err, st, "sweep", "%s", msg);
}
