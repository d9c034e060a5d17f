#include "design/core/error.h"

#include <cstdio>
#include <cstdlib>

namespace design::internal {

void ThrowInputError(const char* /*condition*/, const std::string& message, const char* /*file*/,
                     int /*line*/) {
  // The user sees their own words, not our source location: the message must stand alone.
  throw InputError(message);
}

void AbortDemand(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "design: internal invariant violated: %s at %s:%d\n", condition, file,
               line);
  std::abort();
}

}  // namespace design::internal
