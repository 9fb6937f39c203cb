#pragma once
namespace roughride {
inline constexpr const char* kVersion = "0.1.0";
}
