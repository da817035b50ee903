#pragma once
// A generic sphere-sphere contact for the contact-law tests: two unequal spheres (R_i = 1.5 mm,
// R_j = 0.5 mm, density 1000 kg/m^3) overlapping by about 2 um off the x axis, moving and
// spinning against each other, the spins scaled by `spin`.
#include <granular/core/particles.hpp>

inline granular::particle_store<true> spinning_pair(granular::real spin = 1) {
  using granular::vec3;
  granular::particle_store<true> p;
  const granular::real Ri = 1.5e-3, Rj = 0.5e-3;
  p.add(vec3(0, 0, 0), vec3(0.01, -0.02, 0.005), Ri, 1000);
  p.add(vec3(Ri + Rj - 2e-6, 3e-5, -2e-5), vec3(-0.03, 0.01, 0), Rj, 1000);
  p.rotation.omega[0] = spin * vec3(3, -1, 2);
  p.rotation.omega[1] = spin * vec3(-4, 5, 1);
  return p;
}
