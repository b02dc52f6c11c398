/* Shared by the C test programs: fail loudly with the library's message. */
#ifndef IMPEDANCE_TEST_CHECK_H
#define IMPEDANCE_TEST_CHECK_H
#include <stdio.h>
#include "impedance.h"

#define CHECK(call)                                                                     \
  do {                                                                                  \
    ImpStatus check_status_ = (call);                                                   \
    if (check_status_ != IMP_STATUS_OK) {                                               \
      fprintf(stderr, "%s:%d: %s returned %s: %s\n", __FILE__, __LINE__, #call,        \
              imp_status_name(check_status_), imp_last_error_message());                \
      return 1;                                                                         \
    }                                                                                   \
  } while (0)

#endif
