/* Fusion's AHRS in C on a record of samples, timed per sample (tools/heliest_tools/peer_timing.py's
 * "Fusion (C)" row). Not a copy of Fusion: tools/make-performance compiles this driver at run time
 * against the C sources of the imufusion source distribution pinned in tools/deps/python.txt, with
 * the define that distribution's own build uses (FUSION_USE_NORMAL_SQRT), at -O3.
 *   fusion_timing RECORD QUATERNIONS RUNS SAMPLE_RATE_HZ
 * RECORD: float32 rows of 9 (gyro deg/s, accelerometer g, magnetometer), one per IMU sample.
 * Each run: a fresh FusionAhrs (its default settings but the sample rate, as imufusion's Ahrs with
 * AhrsSettings(sample_rate=...)), one FusionAhrsUpdate and one FusionAhrsGetQuaternion per sample.
 * Prints {"cpu_ns_per_sample", "wall_ns_per_sample"} (medians over the runs, after one warm-up run)
 * and writes the last run's quaternions (float64 rows w, x, y, z; body to Fusion's NWU) to QUATERNIONS. */
#define _POSIX_C_SOURCE 199309L  // clock_gettime

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "Fusion.h"

static double now_ns(clockid_t clock) {
  struct timespec t;
  clock_gettime(clock, &t);
  return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

static int by_value(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

static double median(double* v, int n) {
  qsort(v, (size_t)n, sizeof *v, by_value);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static void run(const float* rec, long n, float rate, double* quat) {
  FusionAhrs ahrs;
  FusionAhrsInitialise(&ahrs);
  FusionAhrsSettings settings = fusionAhrsDefaultSettings;
  settings.sampleRate = rate;
  FusionAhrsSetSettings(&ahrs, &settings);
  for (long k = 0; k < n; ++k) {
    const float* r = rec + 9 * k;
    const FusionVector g = {.array = {r[0], r[1], r[2]}};
    const FusionVector a = {.array = {r[3], r[4], r[5]}};
    const FusionVector m = {.array = {r[6], r[7], r[8]}};
    FusionAhrsUpdate(&ahrs, g, a, m);
    const FusionQuaternion q = FusionAhrsGetQuaternion(&ahrs);
    for (int i = 0; i < 4; ++i) quat[4 * k + i] = q.array[i];
  }
}

int main(int argc, char** argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: fusion_timing RECORD QUATERNIONS RUNS SAMPLE_RATE_HZ\n");
    return 2;
  }
  const int runs = atoi(argv[3]);
  const float rate = (float)atof(argv[4]);
  FILE* f = fopen(argv[1], "rb");
  if (!f || runs < 1 || !(rate > 0.0f)) {
    fprintf(stderr, "fusion_timing: cannot read %s, or RUNS < 1, or a rate not positive\n", argv[1]);
    return 2;
  }
  fseek(f, 0, SEEK_END);
  const long n = ftell(f) / (long)(9 * sizeof(float));
  fseek(f, 0, SEEK_SET);
  float* rec = malloc((size_t)n * 9 * sizeof(float));
  double* quat = malloc((size_t)n * 4 * sizeof(double));
  double* cpu = malloc((size_t)runs * sizeof(double));
  double* wall = malloc((size_t)runs * sizeof(double));
  if (n < 1 || !rec || !quat || !cpu || !wall || fread(rec, 9 * sizeof(float), (size_t)n, f) != (size_t)n) {
    fprintf(stderr, "fusion_timing: %s: no complete record\n", argv[1]);
    return 2;
  }
  fclose(f);
  run(rec, n, rate, quat);  // warm-up
  for (int i = 0; i < runs; ++i) {
    const double c0 = now_ns(CLOCK_PROCESS_CPUTIME_ID), w0 = now_ns(CLOCK_MONOTONIC);
    run(rec, n, rate, quat);
    cpu[i] = now_ns(CLOCK_PROCESS_CPUTIME_ID) - c0;
    wall[i] = now_ns(CLOCK_MONOTONIC) - w0;
  }
  FILE* out = fopen(argv[2], "wb");
  if (!out || fwrite(quat, 4 * sizeof(double), (size_t)n, out) != (size_t)n || fclose(out) != 0) {
    fprintf(stderr, "fusion_timing: cannot write %s\n", argv[2]);
    return 1;
  }
  printf("{\"samples\": %ld, \"runs\": %d, \"cpu_ns_per_sample\": %.3f, \"wall_ns_per_sample\": %.3f}\n", n, runs,
         median(cpu, runs) / (double)n, median(wall, runs) / (double)n);
  free(rec);
  free(quat);
  free(cpu);
  free(wall);
  return 0;
}
