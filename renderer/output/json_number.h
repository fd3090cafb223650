// JSON has no infinity or NaN: a value that is not known (an error not yet
// estimated) is written as null, and null reads back as infinite.
#pragma once
#include <cmath>
#include <nlohmann/json.hpp>

namespace spbpm {

inline nlohmann::json numberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
inline double numberOrInfinity(const nlohmann::json& j) { return j.is_null() ? INFINITY : j.get<double>(); }

}  // namespace spbpm
