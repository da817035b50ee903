#pragma once
// Basic numeric types. SI units everywhere (m, kg, s, N).
#include <cstdint>
#include <Eigen/Core>
#include <Eigen/Geometry> // cross products

namespace granular {

using real = double;
using vec3 = Eigen::Matrix<real, 3, 1>;
using index_t = std::uint32_t;
using species_t = std::uint8_t;

static_assert(sizeof(vec3) == 3 * sizeof(real), "vec3 arrays are used as contiguous 3N reals");

inline constexpr real pi = 3.14159265358979323846;

} // namespace granular
