/* The checks of the C test programs (C99): CHECK(condition, printf format, ...) counts a pass or
 * prints the failure with its file, line and message; OK(call) checks that a toonamp call
 * returned TOONAMP_OK, printing its result name and toonamp_last_error() otherwise;
 * check_summary() prints the tally and gives the exit status. Include it in one program only
 * (its counters are that program's). */
#ifndef TOONAMP_TESTS_C_CHECK_H
#define TOONAMP_TESTS_C_CHECK_H

#include <stdio.h>

#include "toonamp/toonamp_c.h"

static int g_failed = 0, g_passed = 0;

#define CHECK(cond, ...)                                      \
  do {                                                        \
    if (cond) {                                               \
      ++g_passed;                                             \
    } else {                                                  \
      ++g_failed;                                             \
      printf("FAILED %s:%d: %s: ", __FILE__, __LINE__, #cond); \
      printf(__VA_ARGS__);                                    \
      printf("\n");                                           \
    }                                                         \
  } while (0)

#define OK(call)                                                                                         \
  do {                                                                                                   \
    toonamp_result r_ = (call);                                                                          \
    CHECK(r_ == TOONAMP_OK, "%s returned %s: %s", #call, toonamp_result_name(r_), toonamp_last_error()); \
  } while (0)

/* Prints "N checks passed, M failed"; returns 0 when none failed, else 1 (the exit status). */
static int check_summary(void) {
  printf("%d checks passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 ? 0 : 1;
}

#endif
