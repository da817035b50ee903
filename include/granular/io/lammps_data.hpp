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
#include <granular/setup/state_point.hpp>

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

/// Write species s as LAMMPS type s + 1, atoms in id order: atom k + 1 is the sphere in slot
/// slot_by_id[k] (simulation::slot_by_id after a renumbering; empty: slot k).
template <bool Rot>
void write_lammps_data(const std::string& path, const particle_store<Rot>& p, const vec3& lo, const vec3& hi,
                       const std::string& title = "granular initial state", const std::vector<index_t>& slot_by_id = {}) {
  std::ofstream f(path);
  if (!f) throw data_file_error("cannot write LAMMPS data file '" + path + "'");
  int types = 0;
  for (auto s : p.species) types = std::max(types, int(s) + 1);
  f << "# " << title << "\n\n" << p.size() << " atoms\n" << types << " atom types\n\n";
  f << std::setprecision(17);
  f << lo.x() << ' ' << hi.x() << " xlo xhi\n" << lo.y() << ' ' << hi.y() << " ylo yhi\n"
    << lo.z() << ' ' << hi.z() << " zlo zhi\n\nAtoms # sphere\n\n";
  const auto slot = [&](std::size_t k) { return slot_by_id.empty() ? k : static_cast<std::size_t>(slot_by_id[k]); };
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::size_t i = slot(k);
    const real d = 2 * p.radius[i];
    // Density to 12 digits: it was entered as a round number, and writing back the mass's
    // rounding error (999.99999999999977) would make a restart differ by an ulp.
    const real rho = p.mass[i] / (pi * d * d * d / 6.0);
    f << k + 1 << ' ' << int(p.species[i]) + 1 << ' ' << d << ' ' << std::setprecision(12) << rho
      << std::setprecision(17) << ' ' << p.position[i].x() << ' '
      << p.position[i].y() << ' ' << p.position[i].z() << " 0 0 0\n";
  }
  f << "\nVelocities\n\n";
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::size_t i = slot(k);
    f << k + 1 << ' ' << p.velocity[i].x() << ' ' << p.velocity[i].y() << ' ' << p.velocity[i].z();
    if constexpr (Rot)
      f << ' ' << p.rotation.omega[i].x() << ' ' << p.rotation.omega[i].y() << ' ' << p.rotation.omega[i].z();
    else
      f << " 0 0 0";
    f << '\n';
  }
  if (!f) throw data_file_error("error while writing '" + path + "'");
}

namespace detail {
/// read_lammps_data's state between lines: header lines ("N atoms", "lo hi xlo xhi") come
/// first, then sections, each opened by a line that starts with a letter ("Atoms # sphere",
/// "Velocities"). Sections other than Atoms and Velocities are skipped.
class lammps_data_parser {
 public:
  explicit lammps_data_parser(const std::string& path) : path_(path) {}

  /// The title line: counted for the error messages, otherwise ignored.
  void skip_line() { ++line_no_; }

  void read_line(const std::string& line) {
    ++line_no_;
    const std::string body = strip(line);
    std::istringstream in(body);
    std::string w1;
    if (!(in >> w1)) return;
    if (std::isalpha(static_cast<unsigned char>(w1[0]))) {
      section_ = w1;
      if (section_ == "Atoms" && line.find('#') != std::string::npos && line.find("sphere") == std::string::npos)
        fail("Atoms section is not atom_style sphere ('" + line + "')");
      return;
    }
    if (section_.empty()) header_line(body);
    else if (section_ == "Atoms") atom_line(body);
    else if (section_ == "Velocities") velocity_line(body);
  }

  /// Checks the file against its header and sorts the atoms by id.
  lammps_data finish() {
    if (n_atoms_ < 0) throw data_file_error(path_ + ": no 'N atoms' header line");
    if (!box_[0] || !box_[1] || !box_[2])
      throw data_file_error(path_ + ": missing box bounds (xlo xhi, ylo yhi, zlo zhi)");
    if (static_cast<long>(out_.atoms.size()) != n_atoms_)
      throw data_file_error(path_ + ": header says " + std::to_string(n_atoms_) + " atoms, Atoms section has " +
                            std::to_string(out_.atoms.size()));
    std::sort(out_.atoms.begin(), out_.atoms.end(), [](const auto& x, const auto& y) { return x.id < y.id; });
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw data_file_error(path_ + ":" + std::to_string(line_no_) + ": " + what);
  }

  static std::string strip(std::string s) {
    if (auto c = s.find('#'); c != std::string::npos) s.erase(c);
    return s;
  }

  void header_line(const std::string& body) {
    std::istringstream h(body);
    real a, b;
    std::string k1;
    if (body.find("atoms") != std::string::npos && body.find("types") == std::string::npos) {
      h >> n_atoms_;
    } else if (body.find("xlo") != std::string::npos || body.find("ylo") != std::string::npos ||
               body.find("zlo") != std::string::npos) {
      if (!(h >> a >> b >> k1)) fail("bad box line");
      const int ax = k1[0] - 'x';
      if (ax < 0 || ax > 2) fail("bad box keyword '" + k1 + "'");
      out_.lo[ax] = a;
      out_.hi[ax] = b;
      box_[ax] = true;
    }
  }

  void atom_line(const std::string& body) {
    std::istringstream a(body);
    lammps_data::atom at{};
    if (!(a >> at.id >> at.type >> at.diameter >> at.density >> at.x[0] >> at.x[1] >> at.x[2]))
      fail("expected 'id type diameter density x y z'");
    if (!(at.diameter > 0) || !(at.density > 0)) fail("non-positive diameter or density");
    if (index_.count(at.id)) fail("duplicate atom id " + std::to_string(at.id));
    at.v.setZero();
    index_[at.id] = out_.atoms.size();
    out_.atoms.push_back(at);
  }

  void velocity_line(const std::string& body) {
    std::istringstream a(body);
    long id;
    vec3 v, w = vec3::Zero();
    if (!(a >> id >> v[0] >> v[1] >> v[2])) fail("expected 'id vx vy vz [wx wy wz]'");
    a >> w[0] >> w[1] >> w[2]; // atom_style sphere writes the angular velocity too
    auto it = index_.find(id);
    if (it == index_.end()) fail("velocity for unknown atom id " + std::to_string(id));
    out_.atoms[it->second].v = v;
    out_.atoms[it->second].omega = a ? w : vec3::Zero();
  }

  std::string path_;
  int line_no_ = 0;
  lammps_data out_;
  long n_atoms_ = -1;
  bool box_[3] = {false, false, false};
  std::map<long, std::size_t> index_; ///< atom id -> position in out_.atoms
  std::string section_;
};
} // namespace detail

inline lammps_data read_lammps_data(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw data_file_error("cannot open LAMMPS data file '" + path + "'");
  detail::lammps_data_parser parser(path);
  std::string line;
  std::getline(f, line); // title
  parser.skip_line();
  while (std::getline(f, line)) parser.read_line(line);
  return parser.finish();
}

/// The slab's spheres from a LAMMPS data file: the type of the largest diameter is species 0
/// (large), every other type species 1; positions are shifted so that the box starts at
/// x = y = 0; spins come from the Velocities section. A box that is not square in x and y, or
/// an atom that does not fit in 0 < z < sp.H, is refused (a state taken from a running
/// simulation touches the walls: overlaps up to 10% of the radius are allowed). The state
/// point `sp` is set to what the file holds (L, mean diameters, 2D fractions).
inline particle_store<true> slab_from_lammps_data(const lammps_data& d, const std::string& name, slab_state_point& sp) {
  using detail::num;
  const real Lx = d.hi.x() - d.lo.x(), Ly = d.hi.y() - d.lo.y();
  if (!(Lx > 0) || std::abs(Lx - Ly) > 1e-9 * Lx)
    throw data_file_error(name + ": the box must be square in x and y (got " + num(Lx) + " x " + num(Ly) + ")");
  real d_max = 0;
  for (const auto& a : d.atoms) d_max = std::max(d_max, a.diameter);
  int large_type = -1;
  for (const auto& a : d.atoms)
    if (a.diameter == d_max) large_type = a.type;
  particle_store<true> p;
  real sum_d[2] = {0, 0};
  std::size_t cnt[2] = {0, 0};
  for (const auto& a : d.atoms) {
    const real r = 0.5 * a.diameter;
    if (a.x.z() - r < -0.1 * r || a.x.z() + r > sp.H + 0.1 * r)
      throw data_file_error(name + ": atom " + std::to_string(a.id) + " at z = " + num(a.x.z()) + " (radius " + num(r) +
                            ") does not fit in the slab 0 < z < H = " + num(sp.H) +
                            " (wall overlap allowed up to 10% of the radius)");
    const species_t s = a.type == large_type ? 0 : 1;
    const index_t i = p.add(a.x - vec3(d.lo.x(), d.lo.y(), 0), a.v, r, a.density, s);
    p.rotation.omega[i] = a.omega;
    sum_d[s] += a.diameter;
    ++cnt[s];
  }
  sp.L = Lx;
  sp.d_large = sum_d[0] / static_cast<real>(cnt[0]);
  if (cnt[1]) sp.d_small = sum_d[1] / static_cast<real>(cnt[1]);
  sp.phi_large = fraction_2d(cnt[0], sp.L, sp.d_large);
  sp.phi_small = cnt[1] ? fraction_2d(cnt[1], sp.L, sp.d_small) : 0.0;
  return p;
}

} // namespace granular
