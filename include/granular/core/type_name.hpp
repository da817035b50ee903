#pragma once
// The name of a type as the compiler spells it, for messages that name a policy (GCC and
// Clang write it into __PRETTY_FUNCTION__ as "T = name"; elsewhere "a policy").
#include <string_view>

namespace granular {

template <class T>
constexpr std::string_view type_name() {
#if defined(__GNUC__) || defined(__clang__)
  const std::string_view f = __PRETTY_FUNCTION__;
  const auto b = f.find("T = ");
  if (b == std::string_view::npos) return "a policy";
  const auto e = f.find_first_of(";]", b);
  return f.substr(b + 4, e - b - 4);
#else
  return "a policy";
#endif
}

} // namespace granular
