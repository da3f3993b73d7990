#pragma once
// User-facing errors vs internal invariants (see shared/STYLE.md).
// UserError: the user's input or environment is wrong; the message says what and how to fix it.
// Programs catch it at main() and exit non-zero. FSI_ASSERT: our own invariant (debug builds).
#include <cassert>
#include <stdexcept>
#include <string>

namespace fsi {

class UserError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A numerical blow-up (NaN/Inf, runaway energy, divergence): the run stops with this message.
class BlowUpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Another participant or the coupler failed or went silent.
class PeerFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace fsi

#define FSI_ASSERT(cond) assert(cond)
