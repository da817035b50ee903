// expect: satisfaction of [^ ]*SteppingEngine<
// A stepping engine advances the state, shows its pair contacts, saves and loads what it keeps
// and tells its bytes (SteppingEngine). This engine of one's own steps the state but cannot
// show its contacts, so the check of the model rejects it, naming the concept.
#include <cstddef>
#include <cstdint>

#include <granular/contact/laws.hpp>
#include <granular/core/concepts.hpp>
#include <granular/scene.hpp>
#include <granular/simulation_state.hpp>

using my_scene = granular::scene<granular::hertz_mindlin>;
using state = granular::simulation_state<my_scene>;

struct forgetful_engine {
  void run(state& s, std::int64_t steps) { s.n += steps; }
  template <class Archive>
  void save(Archive&, const state&) const {}
  template <class Archive>
  void load(Archive&, state&) {}
  std::size_t memory_bytes() const { return 0; }
};

template <class E>
  requires granular::SteppingEngine<E, state>
void use(E&) {}

int main() {
  forgetful_engine e;
  use(e);
}
