#pragma once
// LAMMPS data files, atom_style sphere: "Atoms # sphere" lines are `id type diameter density
// x y z` (LAMMPS manual, read_data). We write and read them so that granular and LAMMPS can
// start from exactly the same state.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <granular/core/particles.hpp>

namespace granular {

struct data_file_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct lammps_data {
  vec3 lo = vec3::Zero(), hi = vec3::Zero();
  struct atom {
    long id;
    int type;
    real diameter, density;
    vec3 x, v;
    vec3 omega = vec3::Zero(); ///< from the Velocities section's wx wy wz, when present
  };
  std::vector<atom> atoms; ///< sorted by id
};

/// Write species s as LAMMPS type s + 1.
template <bool Rot>
void write_lammps_data(const std::string& path, const particle_store<Rot>& p, const vec3& lo, const vec3& hi,
                       const std::string& title = "granular initial state") {
  std::ofstream f(path);
  if (!f) throw data_file_error("cannot write LAMMPS data file '" + path + "'");
  int types = 0;
  for (auto s : p.species) types = std::max(types, int(s) + 1);
  f << "# " << title << "\n\n" << p.size() << " atoms\n" << types << " atom types\n\n";
  f << std::setprecision(17);
  f << lo.x() << ' ' << hi.x() << " xlo xhi\n" << lo.y() << ' ' << hi.y() << " ylo yhi\n"
    << lo.z() << ' ' << hi.z() << " zlo zhi\n\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    const real d = 2 * p.radius[i];
    // Density to 12 digits: it was entered as a round number, and writing back the mass's
    // rounding error (999.99999999999977) would make a restart differ by an ulp.
    const real rho = p.mass[i] / (pi * d * d * d / 6.0);
    f << i + 1 << ' ' << int(p.species[i]) + 1 << ' ' << d << ' ' << std::setprecision(12) << rho
      << std::setprecision(17) << ' ' << p.position[i].x() << ' '
      << p.position[i].y() << ' ' << p.position[i].z() << " 0 0 0\n";
  }
  f << "\nVelocities\n\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    f << i + 1 << ' ' << p.velocity[i].x() << ' ' << p.velocity[i].y() << ' ' << p.velocity[i].z();
    if constexpr (Rot)
      f << ' ' << p.rotation.omega[i].x() << ' ' << p.rotation.omega[i].y() << ' ' << p.rotation.omega[i].z();
    else
      f << " 0 0 0";
    f << '\n';
  }
  if (!f) throw data_file_error("error while writing '" + path + "'");
}

inline lammps_data read_lammps_data(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw data_file_error("cannot open LAMMPS data file '" + path + "'");
  lammps_data out;
  std::string line;
  long n_atoms = -1;
  int line_no = 0;
  auto fail = [&](const std::string& what) {
    throw data_file_error(path + ":" + std::to_string(line_no) + ": " + what);
  };
  auto strip = [](std::string s) {
    if (auto c = s.find('#'); c != std::string::npos) s.erase(c);
    return s;
  };
  std::getline(f, line); // title
  ++line_no;
  bool box[3] = {false, false, false};
  std::map<long, std::size_t> index;
  std::string section;
  while (std::getline(f, line)) {
    ++line_no;
    const std::string body = strip(line);
    std::istringstream in(body);
    std::string w1;
    if (!(in >> w1)) continue;
    if (std::isalpha(static_cast<unsigned char>(w1[0]))) {
      section = w1;
      if (section == "Atoms" && line.find('#') != std::string::npos && line.find("sphere") == std::string::npos)
        fail("Atoms section is not atom_style sphere ('" + line + "')");
      continue;
    }
    if (section.empty()) { // header
      std::istringstream h(body);
      real a, b;
      std::string k1, k2;
      if (body.find("atoms") != std::string::npos && body.find("types") == std::string::npos) {
        h >> n_atoms;
      } else if (body.find("xlo") != std::string::npos || body.find("ylo") != std::string::npos ||
                 body.find("zlo") != std::string::npos) {
        if (!(h >> a >> b >> k1)) fail("bad box line");
        const int ax = k1[0] - 'x';
        if (ax < 0 || ax > 2) fail("bad box keyword '" + k1 + "'");
        out.lo[ax] = a;
        out.hi[ax] = b;
        box[ax] = true;
      }
      continue;
    }
    std::istringstream a(body);
    if (section == "Atoms") {
      lammps_data::atom at{};
      if (!(a >> at.id >> at.type >> at.diameter >> at.density >> at.x[0] >> at.x[1] >> at.x[2]))
        fail("expected 'id type diameter density x y z'");
      if (!(at.diameter > 0) || !(at.density > 0)) fail("non-positive diameter or density");
      if (index.count(at.id)) fail("duplicate atom id " + std::to_string(at.id));
      at.v.setZero();
      index[at.id] = out.atoms.size();
      out.atoms.push_back(at);
    } else if (section == "Velocities") {
      long id;
      vec3 v, w = vec3::Zero();
      if (!(a >> id >> v[0] >> v[1] >> v[2])) fail("expected 'id vx vy vz [wx wy wz]'");
      a >> w[0] >> w[1] >> w[2]; // atom_style sphere writes the angular velocity too
      auto it = index.find(id);
      if (it == index.end()) fail("velocity for unknown atom id " + std::to_string(id));
      out.atoms[it->second].v = v;
      out.atoms[it->second].omega = a ? w : vec3::Zero();
    }
  }
  if (n_atoms < 0) throw data_file_error(path + ": no 'N atoms' header line");
  if (!box[0] || !box[1] || !box[2]) throw data_file_error(path + ": missing box bounds (xlo xhi, ylo yhi, zlo zhi)");
  if (static_cast<long>(out.atoms.size()) != n_atoms)
    throw data_file_error(path + ": header says " + std::to_string(n_atoms) + " atoms, Atoms section has " +
                          std::to_string(out.atoms.size()));
  std::sort(out.atoms.begin(), out.atoms.end(), [](const auto& x, const auto& y) { return x.id < y.id; });
  return out;
}

} // namespace granular
