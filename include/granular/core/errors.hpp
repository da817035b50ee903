#pragma once
// Errors raised by the library. A simulation_error names the step, the particle and what
// happened, so that a long run stops with a message a user can act on instead of writing
// garbage (NaN, runaway overlap, a sphere escaping the slab).
#include <cstdint>
#include <stdexcept>
#include <string>

namespace granular {

/// Bad input detected before a run starts (a parameter outside its allowed range).
struct invalid_parameter : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// What a numerical sentinel saw.
enum class fault { not_finite, overlap, escaped };

inline const char* to_string(fault f) {
  switch (f) {
  case fault::not_finite: return "non-finite position or velocity";
  case fault::overlap: return "runaway overlap";
  case fault::escaped: return "sphere left the slab";
  }
  return "unknown";
}

/// A run stopped by a sentinel; `step` is the step at which it was detected.
struct simulation_error : std::runtime_error {
  fault kind;
  std::int64_t step;
  std::int64_t particle;
  simulation_error(fault k, std::int64_t s, std::int64_t p, const std::string& detail)
      : std::runtime_error(std::string(to_string(k)) + " at step " + std::to_string(s) +
                           ", particle " + std::to_string(p) + ": " + detail),
        kind(k), step(s), particle(p) {}
};

} // namespace granular
