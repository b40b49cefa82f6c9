#pragma once

namespace frictionlab {
inline constexpr const char* kVersion = "0.2.0";
}
