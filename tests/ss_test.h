/* Minimal test helpers: every check prints the expected and actual values when it fails.
 * Usage: SS_CHECK_NEAR("what", expected, actual, tol); ... return ss_test_finish("suite"); */
#ifndef SS_TEST_H
#define SS_TEST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef SS_TEST_SHARED_COUNTERS
/* one pair of counters for the whole program, defined once (tests/engine_motion.c): the checks of
 * a harness in another file count in the suite's totals */
extern int ss_test_failures, ss_test_checks;
#else
static int ss_test_failures = 0;
static int ss_test_checks = 0;
#endif

/* |actual - expected| <= tol, and both finite. */
#define SS_CHECK_NEAR(what, expected, actual, tol)                                            \
    do {                                                                                      \
        double ss_e_ = (double)(expected), ss_a_ = (double)(actual), ss_t_ = (double)(tol);  \
        ss_test_checks++;                                                                     \
        if (!(isfinite(ss_a_) && fabs(ss_a_ - ss_e_) <= ss_t_)) {                             \
            ss_test_failures++;                                                               \
            fprintf(stderr, "%s:%d: FAIL %s: expected %.12g, actual %.12g, |diff| %.3g > tol %.3g\n", \
                    __FILE__, __LINE__, (what), ss_e_, ss_a_, fabs(ss_a_ - ss_e_), ss_t_);   \
        }                                                                                     \
    } while (0)

/* Relative: |actual - expected| <= rel * |expected| (+ abs floor). */
#define SS_CHECK_REL(what, expected, actual, rel, abs_floor)                                  \
    SS_CHECK_NEAR(what, expected, actual, (rel) * fabs((double)(expected)) + (abs_floor))

#define SS_CHECK(what, cond)                                                                  \
    do {                                                                                      \
        ss_test_checks++;                                                                     \
        if (!(cond)) {                                                                        \
            ss_test_failures++;                                                               \
            fprintf(stderr, "%s:%d: FAIL %s: condition false: %s\n", __FILE__, __LINE__,     \
                    (what), #cond);                                                           \
        }                                                                                     \
    } while (0)

/* Integer equality. */
#define SS_CHECK_EQ_INT(what, expected, actual)                                               \
    do {                                                                                      \
        long ss_e_ = (long)(expected), ss_a_ = (long)(actual);                                \
        ss_test_checks++;                                                                     \
        if (ss_e_ != ss_a_) {                                                                 \
            ss_test_failures++;                                                               \
            fprintf(stderr, "%s:%d: FAIL %s: expected %ld, actual %ld\n", __FILE__, __LINE__, \
                    (what), ss_e_, ss_a_);                                                    \
        }                                                                                     \
    } while (0)

/* SUBSIM_TEST_SCALE=quick (scripts/memcheck.sh, the suite under valgrind): the tests that are
 * heavy under valgrind run a smaller workload (shorter runs, fewer samples), the same checks
 * where they still apply. */
static inline int ss_test_quick(void)
{
    const char *s = getenv("SUBSIM_TEST_SCALE");
    return s && strcmp(s, "quick") == 0;
}

static inline int ss_test_finish(const char *suite)
{
    printf("%s: %d checks, %d failed\n", suite, ss_test_checks, ss_test_failures);
    return ss_test_failures == 0 ? 0 : 1;
}

#endif
