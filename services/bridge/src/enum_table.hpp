// An enum of a core and the data model's enum for it as one table of pairs, read both ways:
// each map is written once, as rows.
#pragma once

#include <optional>
#include <utility>

namespace mitori::bridge {

template <class Core, class Idl, size_t N>
std::optional<Idl> idl_of(const std::pair<Core, Idl> (&table)[N], Core value) {
  for (const auto& [core, idl] : table)
    if (core == value) return idl;
  return std::nullopt;
}

// nullopt for a value no row has (a foreign writer's).
template <class Core, class Idl, size_t N>
std::optional<Core> core_of(const std::pair<Core, Idl> (&table)[N], Idl value) {
  for (const auto& [core, idl] : table)
    if (idl == value) return core;
  return std::nullopt;
}

}  // namespace mitori::bridge
