/* LD_PRELOAD shim for bench/cold_start.sh (MAIN_THREAD=1): at exit, appends the CPU time
 * (user + sys, ms) of the process's main thread and of the whole process to the file named
 * by $FRODE_MAIN_THREAD_OUT. With the fft history's planning on other threads, the main
 * thread's CPU is the solve's critical path on a free second core, and unlike wall time it
 * is measurable on a loaded machine. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>

static double Ms(const struct rusage* r) {
  return (r->ru_utime.tv_sec + r->ru_stime.tv_sec) * 1e3 +
         (r->ru_utime.tv_usec + r->ru_stime.tv_usec) / 1e3;
}

__attribute__((destructor)) static void Report(void) {
  const char* path = getenv("FRODE_MAIN_THREAD_OUT");
  if (!path) return;
  struct rusage thread, process;
  getrusage(RUSAGE_THREAD, &thread);  /* destructors run on the exiting main thread */
  getrusage(RUSAGE_SELF, &process);
  FILE* out = fopen(path, "a");
  if (!out) return;
  fprintf(out, "%.3f %.3f\n", Ms(&thread), Ms(&process));
  fclose(out);
}
