/* Memory bandwidth of this machine as the explicit step sees it: the STREAM triad
 * a[i] = b[i] + s c[i] (24 bytes moved per element), best of `reps`, on three arrays of
 * `n` doubles. docs/performance.md quotes it for working sets in L2, L3 and memory:
 *
 *   gcc -O2 -o target/triad benches/triad.c
 *   for n in 100000 1000000 4000000 30000000; do target/triad $n 20; done
 */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: triad N REPS\n");
        return 2;
    }
    size_t n = strtoul(argv[1], NULL, 10);
    int reps = atoi(argv[2]);
    double *a = malloc(n * 8), *b = malloc(n * 8), *c = malloc(n * 8);
    if (!a || !b || !c) return 1;
    for (size_t i = 0; i < n; i++) { a[i] = 1.0; b[i] = 2.0; c[i] = 3.0; }
    double best = 1e30;
    for (int r = 0; r < reps; r++) {
        double t = now();
        for (size_t i = 0; i < n; i++) a[i] = b[i] + 1.1 * c[i];
        t = now() - t;
        if (t < best) best = t;
    }
    printf("n = %zu (%.1f MB): triad %.2f GB/s (best of %d; check %g)\n", n, 24.0 * n / 1e6,
           24.0 * n / best / 1e9, reps, a[n / 2]);
    return 0;
}
