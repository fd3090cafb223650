// The small registries that map a scene file's `type:` names to constructors.
#pragma once
#include <map>
#include <string>

namespace spbpm {

template <typename Factory>
using Registry = std::map<std::string, Factory>;

/// The factory registered under `type`, or nullptr for an unknown type.
template <typename Factory>
Factory findFactory(const Registry<Factory>& registry, const std::string& type) {
    auto it = registry.find(type);
    return it == registry.end() ? nullptr : it->second;
}

}  // namespace spbpm
