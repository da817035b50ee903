// expect: satisfaction of [^ ]*DampingModel<Damping>
// A damping policy without `coefficient(params, m_eff, stiffness)` is not a DampingModel:
// contact_law rejects it, naming the concept.
#include <granular/contact/contact_law.hpp>
#include <granular/contact/hertz.hpp>
#include <granular/contact/mindlin.hpp>

struct viscous_typo {
  struct params {
    double c;
  };
  // misspelt: the concept asks for `coefficient`
  static double coeficient(const params& p, double, double) { return p.c; }
};

using broken = granular::contact_law<granular::hertz, viscous_typo, granular::mindlin>;

int main() {
  broken::params p{};
  (void)p;
}
