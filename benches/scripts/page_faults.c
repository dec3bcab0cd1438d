/* What a fresh anonymous page costs on this machine: touches N MiB of new memory one 4 KiB
 * page at a time, then the same with MAP_POPULATE, then (with "huge") madvised huge pages.
 * Build and run: cc -O2 -o /tmp/page_faults benches/scripts/page_faults.c && /tmp/page_faults 40
 * (and /tmp/page_faults 40 huge). Each line is one fresh mapping; the first of a run may be
 * slower (memory the host has to back again). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

int main(int argc, char **argv) {
    size_t n = (size_t)(argc > 1 ? atoi(argv[1]) : 40) << 20;
    int huge = argc > 2 && strcmp(argv[2], "huge") == 0;
    size_t align = (size_t)2 << 20;
    for (int r = 0; r < 5; r++) {
        char *p = mmap(0, n + align, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        char *a = (char *)(((size_t)p + align - 1) & ~(align - 1));
        if (huge) madvise(a, n, MADV_HUGEPAGE);
        double t0 = now();
        for (size_t i = 0; i < n; i += 4096) a[i] = 1;
        double t1 = now();
        munmap(p, n + align);
        char *q = mmap(0, n, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
        double t2 = now();
        q[0] = 1;
        munmap(q, n);
        printf("%zu MiB%s: touch %.2f ms (%.2f us per 4 KiB page), MAP_POPULATE %.2f ms\n", n >> 20,
               huge ? " (huge pages advised)" : "", (t1 - t0) * 1e3, (t1 - t0) * 1e6 / (n / 4096),
               (t2 - t1) * 1e3);
    }
    return 0;
}
