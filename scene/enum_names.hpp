#pragma once
// One table of names per enum. An enum's names are written once, next to the enum, and every
// conversion reads that table: to text (files, messages), from text (command line, suite and
// scene files, gates) and the list of choices (help, errors).
//
//   inline constexpr EnumNames<Shading, 3> kShadingNames{{{Shading::Flat, "flat"}, ...}};
//   nameOf(kShadingNames, Shading::Flat) == "flat"; valueOf(kShadingNames, "flat") == Shading::Flat
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace valo::scene {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

template <class E, std::size_t N>
using EnumNames = std::array<EnumName<E>, N>;

// "?" for a value the table lacks (a cast integer), so that a message still prints.
template <class E, std::size_t N>
constexpr const char* nameOf(const EnumNames<E, N>& names, E value) {
  for (const EnumName<E>& n : names)
    if (n.value == value) return n.name;
  return "?";
}

template <class E, std::size_t N>
constexpr std::optional<E> valueOf(const EnumNames<E, N>& names, std::string_view name) {
  for (const EnumName<E>& n : names)
    if (name == n.name) return n.value;
  return std::nullopt;
}

// The names in table order, e.g. for CLI::IsMember and "must be one of" messages.
template <class E, std::size_t N>
std::vector<std::string> allNames(const EnumNames<E, N>& names) {
  std::vector<std::string> all;
  for (const EnumName<E>& n : names) all.emplace_back(n.name);
  return all;
}

}  // namespace valo::scene
