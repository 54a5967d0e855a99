/// @file version.h
#pragma once

namespace charmix {
inline constexpr const char* kVersion = "0.1.0";
}
