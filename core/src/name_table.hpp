// The names of an enum's values, looked up both ways: one table serves a to_string and its parse.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>

namespace whirlbench::detail {

template <class E, std::size_t N>
struct NameTable {
  std::array<std::pair<E, std::string_view>, N> entries;

  // The name of `value`; `fallback` for a value the table does not list.
  constexpr std::string_view name(E value, std::string_view fallback) const {
    for (const auto& [e, text] : entries) {
      if (e == value) return text;
    }
    return fallback;
  }

  // The value named `text`, std::nullopt for a name the table does not list.
  constexpr std::optional<E> parse(std::string_view text) const {
    for (const auto& [e, entry_name] : entries) {
      if (entry_name == text) return e;
    }
    return std::nullopt;
  }
};

}  // namespace whirlbench::detail
