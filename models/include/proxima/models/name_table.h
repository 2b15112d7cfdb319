#ifndef PROXIMA_MODELS_NAME_TABLE_H_
#define PROXIMA_MODELS_NAME_TABLE_H_

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace proxima {

/// The names of an enum's values, one table per enum: the parser, the
/// printer and the command line's list of choices all read it.
template <class Enum>
using NameTable = std::initializer_list<std::pair<const char*, Enum>>;

/// The value named `name`; throws std::invalid_argument naming `what` and
/// listing the names.
template <class Enum>
Enum ParseName(const std::string& name, NameTable<Enum> table, const char* what) {
  std::string expected;
  std::size_t i = 0;
  for (const auto& [text, value] : table) {
    if (name == text) return value;
    expected += (i == 0 ? "" : i + 1 == table.size() ? " or " : ", ") + std::string(text);
    ++i;
  }
  throw std::invalid_argument("unknown " + std::string(what) + " '" + name + "' (expected " +
                              expected + ")");
}

/// The name of `value`, "unknown" if the table lacks it.
template <class Enum>
std::string NameOf(Enum value, NameTable<Enum> table) {
  for (const auto& [text, v] : table) {
    if (v == value) return text;
  }
  return "unknown";
}

/// Every name in the table, in its order.
template <class Enum>
std::vector<std::string> NamesOf(NameTable<Enum> table) {
  std::vector<std::string> names;
  for (const auto& entry : table) names.emplace_back(entry.first);
  return names;
}

}  // namespace proxima

#endif  // PROXIMA_MODELS_NAME_TABLE_H_
