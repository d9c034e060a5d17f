#pragma once
// Error handling conventions (after Drake's drake_assert.h):
//  - bad *input* (a value a user supplied) throws design::InputError through
//    DESIGN_THROW_UNLESS, with a message that names the field and the allowed range;
//  - a broken internal invariant aborts through DESIGN_DEMAND: it is a bug, not an input.
//  - numerical non-convergence is neither: it is reported in the result value's status.

#include <stdexcept>
#include <string>

namespace design {

/// Thrown when user-supplied input is invalid. The message is meant for the user.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace internal {
[[noreturn]] void ThrowInputError(const char* condition, const std::string& message,
                                  const char* file, int line);
[[noreturn]] void AbortDemand(const char* condition, const char* file, int line);
}  // namespace internal

}  // namespace design

/// Throws design::InputError(message) unless `condition` holds.
#define DESIGN_THROW_UNLESS(condition, message)                                        \
  do {                                                                                 \
    if (!(condition)) {                                                                \
      ::design::internal::ThrowInputError(#condition, (message), __FILE__, __LINE__);  \
    }                                                                                  \
  } while (false)

/// Aborts with a diagnostic unless the internal invariant `condition` holds.
#define DESIGN_DEMAND(condition)                                           \
  do {                                                                     \
    if (!(condition)) {                                                    \
      ::design::internal::AbortDemand(#condition, __FILE__, __LINE__);     \
    }                                                                      \
  } while (false)
