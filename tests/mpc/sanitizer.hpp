// Whether this test binary runs under AddressSanitizer (CI's second pass, .ci/run): the
// Ipopt cross-checks then check a tenth of the instances (the sanitizer run is about memory
// errors; the numerical agreement is checked on all 1000 instances in the normal build).
#pragma once

namespace rstep::mpc::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

/// Every `ipoptEvery()`-th instance is compared with Ipopt (all in a normal build).
inline constexpr int ipoptEvery() { return kSanitized ? 10 : 1; }

}  // namespace rstep::mpc::test
