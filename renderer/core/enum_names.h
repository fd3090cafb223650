// One name table per enum (Tungsten's StringableEnum): the names a scene file,
// a queue or the command line spell a value with, read and written through the
// same table, so that a name is never compared in two places.
#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace spbpm {

template <typename E, size_t N>
struct EnumNames {
    std::array<std::pair<E, std::string_view>, N> entries;

    /// The name of e (every value of E has one).
    std::string_view name(E e) const {
        for (const auto& [value, name] : entries)
            if (value == e) return name;
        return "?";
    }
    std::optional<E> find(std::string_view name) const {
        for (const auto& [value, n] : entries)
            if (n == name) return value;
        return std::nullopt;
    }
    /// "sync, async or semisync" (or with "and"), for messages.
    std::string alternatives(std::string_view last = "or") const {
        std::string s;
        for (size_t i = 0; i < N; ++i)
            s += (i == 0 ? "" : i + 1 == N ? " " + std::string(last) + " " : ", ") + std::string(entries[i].second);
        return s;
    }
};

}  // namespace spbpm
