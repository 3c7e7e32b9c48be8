/* A test fixture for clock_step.test, preloaded into the nodelet manager (clock_shift_exec): CLOCK_REALTIME, and
 * so ros::Time, gettimeofday() and time(), read ahead or behind by an offset that the test sets at the instant it
 * chooses, by writing the offset into a file this library maps. The monotonic clocks stay real. Unlike
 * libfaketime, which re-reads its file on whole seconds of its own, the step happens when the test writes it, so
 * the test can place it inside a watchdog's timeout.
 *
 * FW_CLOCK_SHIFT_FILE names the file: its first 8 bytes are the offset, a little-endian int64 of nanoseconds
 * (a missing or short file is an offset of 0). */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

static volatile const int64_t* shift_map;
static int (*real_clock_gettime)(clockid_t, struct timespec*);

__attribute__((constructor)) static void fw_clock_shift_init(void) {
  real_clock_gettime = (int (*)(clockid_t, struct timespec*))dlsym(RTLD_NEXT, "clock_gettime");
  const char* path = getenv("FW_CLOCK_SHIFT_FILE");
  if (!path) return;
  int fd = open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  struct stat st;
  if (fstat(fd, &st) == 0 && st.st_size >= (off_t)sizeof(int64_t)) {
    void* m = mmap(NULL, sizeof(int64_t), PROT_READ, MAP_SHARED, fd, 0);
    if (m != MAP_FAILED) shift_map = (volatile const int64_t*)m;
  }
  close(fd);
}

static int64_t shift(void) { return shift_map ? __atomic_load_n(shift_map, __ATOMIC_ACQUIRE) : 0; }

static void add(struct timespec* ts, int64_t ns) {
  int64_t t = (int64_t)ts->tv_sec * 1000000000LL + ts->tv_nsec + ns;
  ts->tv_sec = (time_t)(t / 1000000000LL);
  ts->tv_nsec = (long)(t % 1000000000LL);
  if (ts->tv_nsec < 0) {
    ts->tv_nsec += 1000000000L;
    ts->tv_sec -= 1;
  }
}

int clock_gettime(clockid_t clock, struct timespec* ts) {
  if (!real_clock_gettime) real_clock_gettime = (int (*)(clockid_t, struct timespec*))dlsym(RTLD_NEXT, "clock_gettime");
  const int r = real_clock_gettime(clock, ts);
  if (r == 0 && (clock == CLOCK_REALTIME || clock == CLOCK_REALTIME_COARSE)) add(ts, shift());
  return r;
}

int gettimeofday(struct timeval* tv, void* tz) {
  (void)tz;
  struct timespec ts;
  if (clock_gettime(CLOCK_REALTIME, &ts) != 0) return -1;
  tv->tv_sec = ts.tv_sec;  /* declared nonnull by glibc */
  tv->tv_usec = ts.tv_nsec / 1000;
  return 0;
}

time_t time(time_t* out) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  if (out) *out = ts.tv_sec;
  return ts.tv_sec;
}
