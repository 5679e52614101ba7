#pragma once
// One visitor out of several lambdas, for std::visit over a variant:
//   std::visit(Overloaded{[](const A&) {...}, [](const B&) {...}}, value);

namespace porthos {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace porthos
