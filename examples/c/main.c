/* Runs a G-code program through contour's C ABI and writes the trace in the format of
 * `contour simulate --trace` (the same bytes, for the same program and machine).
 *
 *   contour-c-example FILE OUT.csv [--machine M.toml] [--realtime]
 *
 * By default cycle k is computed right after planning, one after the other, as fast as
 * possible (t = k*T is the machine's time, not the wall clock). With --realtime a planning
 * thread keeps the queue filled while the main thread runs each cycle at its deadline,
 * k*T after the start, as a controller's real-time loop does (the trace is still written
 * from it here; a real controller would hand the setpoints to its drives instead). */

#define _GNU_SOURCE
#include <errno.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "contour.h"

/* Pieces in the queue: enough for 0.25 s of motion at the longest (pieces last at most 2 ms)
 * and for the short pieces one cycle may pass. */
#define CAPACITY 128

/* Reads a whole file; NULL on failure. */
static char *read_file(const char *path, size_t *len) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    size_t got;
    while (buf && (got = fread(buf + n, 1, cap - n, f)) > 0) {
        n += got;
        if (n == cap) {
            char *bigger = realloc(buf, cap *= 2);
            if (!bigger) { free(buf); buf = NULL; }
            buf = bigger;
        }
    }
    int failed = ferror(f);
    fclose(f);
    if (failed) { free(buf); return NULL; }
    *len = n;
    return buf;
}

/* Prints the calling thread's last contour error. */
static void report(const char *what, ContourStatus status) {
    char msg[1024];
    contour_last_error(msg, sizeof msg);
    fprintf(stderr, "%s: error: %s (%s)\n", what, msg, contour_status_text(status));
}

/* --realtime: the planning thread. */
struct planning {
    ContourKernel *kernel;
    atomic_bool stop;
    atomic_int status; /* the first failure */
};

static void *plan_loop(void *arg) {
    struct planning *p = arg;
    struct timespec pause = {0, 500 * 1000}; /* 0.5 ms */
    while (!atomic_load(&p->stop)) {
        ContourStatus s = contour_plan_ahead(p->kernel, NULL);
        if (s != CONTOUR_STATUS_OK) {
            report("planning", s);
            atomic_store(&p->status, (int)s);
            return NULL;
        }
        nanosleep(&pause, NULL);
    }
    return NULL;
}

static void add_ns(struct timespec *t, long long ns) {
    long long total = t->tv_nsec + ns;
    t->tv_sec += total / 1000000000LL;
    t->tv_nsec = total % 1000000000LL;
}

int main(int argc, char **argv) {
    const char *machine_path = NULL;
    int realtime = 0;
    const char *files[2];
    int nfiles = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--machine") == 0 && i + 1 < argc) machine_path = argv[++i];
        else if (strcmp(argv[i], "--realtime") == 0) realtime = 1;
        else if (nfiles < 2) files[nfiles++] = argv[i];
        else nfiles = 3;
    }
    if (nfiles != 2) {
        fprintf(stderr, "usage: %s FILE OUT.csv [--machine M.toml] [--realtime]\n", argv[0]);
        return 2;
    }
    const char *program_path = files[0], *out_path = files[1];

    size_t machine_len = 0, program_len = 0;
    char *machine = machine_path ? read_file(machine_path, &machine_len) : calloc(1, 1);
    if (!machine) { perror(machine_path); return 2; }
    char *program = read_file(program_path, &program_len);
    if (!program) { perror(program_path); return 2; }

    ContourKernel *h = NULL;
    ContourStatus s = contour_new_from_toml(machine, machine_len, CAPACITY, NULL, &h);
    if (s != CONTOUR_STATUS_OK) { report(machine_path ? machine_path : "machine", s); return 2; }
    s = contour_push_program(h, program, program_len, CONTOUR_DIALECT_AUTO);
    if (s == CONTOUR_STATUS_OK) s = contour_finish(h);
    if (s != CONTOUR_STATUS_OK) { report(program_path, s); return 2; }
    free(program);
    free(machine);

    FILE *out = fopen(out_path, "w");
    if (!out) { perror(out_path); return 2; }
    char row[512];
    size_t n = contour_trace_header(h, row, sizeof row);
    fwrite(row, 1, n, out);

    struct planning planner = {h, false, CONTOUR_STATUS_OK};
    pthread_t thread;
    struct timespec deadline;
    long long period_ns = (long long)(contour_period_s(h) * 1e9 + 0.5);
    if (realtime) {
        /* Fill the queue first, then let the planning thread keep it filled. */
        s = contour_plan_ahead(h, NULL);
        if (s != CONTOUR_STATUS_OK) goto failed;
        if (pthread_create(&thread, NULL, plan_loop, &planner) != 0) { perror("thread"); return 2; }
        clock_gettime(CLOCK_MONOTONIC, &deadline);
    }
    uint64_t starved = 0;
    for (uint64_t k = 0;; k++) {
        if (realtime) {
            if ((s = (ContourStatus)atomic_load(&planner.status)) != CONTOUR_STATUS_OK) goto failed;
            clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, NULL);
            add_ns(&deadline, period_ns);
        } else if ((s = contour_plan_ahead(h, NULL)) != CONTOUR_STATUS_OK) {
            goto failed;
        }
        ContourSetpoint sp;
        if ((s = contour_cycle(h, k, &sp)) != CONTOUR_STATUS_OK) goto failed;
        if (sp.flags & CONTOUR_FLAG_STARVED) starved++;
        if (sp.flags & CONTOUR_FLAG_END) {
            if (realtime) {
                /* This thread plans from now on (contour_motion_cycles is a planning call). */
                atomic_store(&planner.stop, true);
                pthread_join(thread, NULL);
                realtime = 0;
            }
            /* contour simulate writes the cycles 0..cycles; the end repeats at rest. */
            uint64_t cycles = 0;
            if ((s = contour_motion_cycles(h, &cycles)) != CONTOUR_STATUS_OK) goto failed;
            for (; k < cycles; k++) {
                if (k > sp.k && (s = contour_cycle(h, k, &sp)) != CONTOUR_STATUS_OK) goto failed;
                n = contour_trace_row(h, &sp, row, sizeof row);
                if (fwrite(row, 1, n, out) != n) { perror(out_path); return 2; }
            }
            break;
        }
        n = contour_trace_row(h, &sp, row, sizeof row);
        if (fwrite(row, 1, n, out) != n) { perror(out_path); return 2; }
    }
    if (fclose(out) != 0) { perror(out_path); return 2; }
    if (starved) fprintf(stderr, "%s: %llu starved cycles\n", program_path, (unsigned long long)starved);
    contour_free(h);
    return 0;

failed:
    if (realtime) {
        atomic_store(&planner.stop, true);
        pthread_join(thread, NULL);
    }
    /* A failure of the planning thread was reported there (the message is per thread). */
    if (!realtime || atomic_load(&planner.status) == CONTOUR_STATUS_OK) report(program_path, s);
    fclose(out);
    remove(out_path); /* as contour simulate: no trace of a program that fails */
    contour_free(h);
    return 1;
}
