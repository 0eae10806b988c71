/* Starting gnuplot without a shell, quoting strings for its scripts, checking its PNGs. */
#define _POSIX_C_SOURCE 200809L
#include "subsim_io/plots.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

/* One byte of a quoted string: a ' closes the single-quoted string, appends "'" (a double-quoted
 * string of that one character: nothing in it is substituted) and opens the next one (gnuplot's
 * own doubled-quote escape misparses at the start of a string); control characters become a
 * space. */
#define QUOTE_SEQ "'.\"'\".'"
static size_t quoted_byte(unsigned char c, char out[8])
{
    if (c == '\'') {
        memcpy(out, QUOTE_SEQ, 7);
        return 7;
    }
    out[0] = (c < 0x20 || c == 0x7f) ? ' ' : (char)c;
    return 1;
}

int ss_gp_quote(const char *s, char *out, size_t n)
{
    if (n < 3) {
        if (n > 0) out[0] = '\0';
        return -1;
    }
    size_t j = 0;
    out[j++] = '\'';
    int cut = 0;
    for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; p++) {
        char b[8];
        size_t k = quoted_byte(*p, b);
        if (j + k + 2 > n) {
            cut = 1;
            /* do not leave half a UTF-8 character */
            while (j > 1 && ((unsigned char)out[j - 1] & 0xC0) == 0x80) j--;
            if (j > 1 && ((unsigned char)out[j - 1] & 0xC0) == 0xC0) j--;
            break;
        }
        memcpy(out + j, b, k);
        j += k;
    }
    out[j++] = '\'';
    out[j] = '\0';
    return cut ? -1 : 0;
}

void ss_gp_fputq(FILE *f, const char *s)
{
    fputc('\'', f);
    for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; p++) {
        char b[8];
        size_t k = quoted_byte(*p, b);
        fwrite(b, 1, k, f);
    }
    fputc('\'', f);
}

int ss_png_complete(const char *path)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    unsigned char a[8], b[12];
    int ok = fread(a, 1, 8, f) == 8 && !memcmp(a, sig, 8) && fseek(f, -12, SEEK_END) == 0 &&
             fread(b, 1, 12, f) == 12 && !memcmp(b, iend, 12);
    fclose(f);
    return ok;
}

/* The first line of dir/gnuplot.log that says something, into out. */
static void first_log_line(const char *dir, char *out, size_t n)
{
    char p[1400];
    out[0] = '\0';
    snprintf(p, sizeof p, "%s/gnuplot.log", dir);
    FILE *f = fopen(p, "r");
    if (!f) return;
    char line[400];
    while (fgets(line, sizeof line, f)) {
        size_t k = strlen(line);
        while (k > 0 && (line[k - 1] == '\n' || line[k - 1] == '\r' || line[k - 1] == ' ')) line[--k] = '\0';
        if (k > 0 && strspn(line, " ^") != k) {
            snprintf(out, n, "%s", line);
            /* gnuplot names the error on the line after the echoed command: prefer it */
            if (strstr(line, "line ") || strstr(line, "rror") || !fgets(line, sizeof line, f)) break;
        }
    }
    fclose(f);
}

ssStatus ss_gnuplot_run(const char *dir, const char *script, const char *const *outputs, int n_outputs,
                        ssError *err)
{
    /* everything the child needs is prepared before fork (only async-signal-safe calls after) */
    char *const argv[] = {(char *)"gnuplot", (char *)script, NULL};
    pid_t pid = fork();
    if (pid < 0) {
        return ss_error_set(err, SS_ERR_IO, "plots", "cannot start gnuplot: %s", strerror(errno));
    }
    if (pid == 0) {
        if (chdir(dir) != 0) _exit(126);
        int nul = open("/dev/null", O_RDWR);
        int log = open("gnuplot.log", O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (nul >= 0) {
            dup2(nul, 0);
            dup2(nul, 1);
        }
        if (log >= 0) dup2(log, 2);
        execvp("gnuplot", argv);
        _exit(127);
    }
    int st = 0;
    while (waitpid(pid, &st, 0) < 0) {
        if (errno != EINTR) {
            return ss_error_set(err, SS_ERR_IO, "plots", "waiting for gnuplot: %s", strerror(errno));
        }
    }
    char line[300];
    first_log_line(dir, line, sizeof line);
    ssStatus rc = SS_OK;
    if (WIFSIGNALED(st)) {
        rc = ss_error_set(err, SS_ERR_IO, "plots", "gnuplot was killed by signal %d%s%s", WTERMSIG(st),
                          line[0] ? ": " : "", line);
    } else if (WEXITSTATUS(st) == 127) {
        rc = ss_error_set(err, SS_ERR_IO, "plots", "%s",
                          "gnuplot is not installed or not on PATH (Debian: apt-get install gnuplot-nox; or use "
                          "--no-plots)");
    } else if (WEXITSTATUS(st) != 0) {
        rc = ss_error_set(err, SS_ERR_IO, "plots", "gnuplot failed (exit status %d)%s%s", WEXITSTATUS(st),
                          line[0] ? ": " : "", line);
    }
    char p[1400];
    for (int i = 0; i < n_outputs; i++) {
        snprintf(p, sizeof p, "%s/%s", dir, outputs[i]);
        if (!ss_png_complete(p)) {
            if (rc == SS_OK)
                rc = ss_error_set(err, SS_ERR_IO, "plots", "%s is incomplete or missing (disk full?)%s%s", outputs[i],
                                  line[0] ? "; gnuplot: " : "", line);
        }
    }
    if (rc != SS_OK) {
        for (int i = 0; i < n_outputs; i++) {
            snprintf(p, sizeof p, "%s/%s", dir, outputs[i]);
            if (!ss_png_complete(p)) remove(p);
        }
        return rc;
    }
    snprintf(p, sizeof p, "%s/gnuplot.log", dir);
    remove(p);
    return SS_OK;
}
