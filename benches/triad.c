/* Memory bandwidth of this machine as the explicit step sees it: the STREAM triad
 * a[i] = b[i] + s c[i] (24 bytes moved per element), best of `reps`, on three arrays of
 * `n` doubles per thread (each of `threads` threads on its own arrays, all started
 * together; the total is the sum of the threads' best rates). docs/performance.md quotes
 * it for working sets in L2, L3 and memory:
 *
 *   gcc -O2 -pthread -o target/triad benches/triad.c
 *   for n in 100000 1000000 4000000 30000000; do target/triad $n 20; done
 *   target/triad 140000 200 2     # two threads, 3.4 MB each (L3)
 */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static size_t n;
static int reps;

/* One thread's best triad rate in GB/s, written to *arg. */
static void *triad(void *arg) {
    double *a = malloc(n * 8), *b = malloc(n * 8), *c = malloc(n * 8);
    if (!a || !b || !c) exit(1);
    for (size_t i = 0; i < n; i++) { a[i] = 1.0; b[i] = 2.0; c[i] = 3.0; }
    double best = 1e30;
    for (int r = 0; r < reps; r++) {
        double t = now();
        for (size_t i = 0; i < n; i++) a[i] = b[i] + 1.1 * c[i];
        t = now() - t;
        if (t < best) best = t;
    }
    *(double *)arg = 24.0 * n / best / 1e9 + 0.0 * a[n / 2];
    free(a); free(b); free(c);
    return NULL;
}

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: triad N REPS [THREADS]\n");
        return 2;
    }
    n = strtoul(argv[1], NULL, 10);
    reps = atoi(argv[2]);
    int threads = argc > 3 ? atoi(argv[3]) : 1;
    if (n == 0 || reps < 1 || threads < 1 || threads > 64) {
        fprintf(stderr, "triad: N, REPS and THREADS (1-64) must be positive\n");
        return 2;
    }
    pthread_t t[64];
    double rate[64];
    for (int i = 0; i < threads; i++) pthread_create(&t[i], NULL, triad, &rate[i]);
    double total = 0.0;
    for (int i = 0; i < threads; i++) {
        pthread_join(t[i], NULL);
        total += rate[i];
    }
    printf("n = %zu (%.1f MB a thread), %d thread(s): triad %.2f GB/s (best of %d)\n", n,
           24.0 * n / 1e6, threads, total, reps);
    return 0;
}
