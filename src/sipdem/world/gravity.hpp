#pragma once
// |g| of every scene sipdem builds (the hopper, the probe's benches) and of the studies'
// Beverloo fits, m/s^2; a World's gravity vector starts as (0, -standard_gravity).

namespace sipdem {

inline constexpr double standard_gravity = 9.81;

}  // namespace sipdem
