// Which sanitizer this test binary was built with (CMAPS_SANITIZE, CMAPS_TSAN;
// docs/SANITIZERS.md), detected at compile time: GCC defines __SANITIZE_ADDRESS__ /
// __SANITIZE_THREAD__, clang answers __has_feature. Tests that wait on real work (a
// build over RPC) scale their deadlines by kSanitizerSlowdown, so that a deadline sized
// for Release does not expire under a sanitizer's slowdown and fail as if it had hung.
#ifndef CMAPS_TESTS_TESTING_SANITIZERS_H_
#define CMAPS_TESTS_TESTING_SANITIZERS_H_

#if defined(__SANITIZE_ADDRESS__)
#define CMAPS_TEST_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CMAPS_TEST_ADDRESS_SANITIZER 1
#endif
#endif

#if defined(__SANITIZE_THREAD__)
#define CMAPS_TEST_THREAD_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define CMAPS_TEST_THREAD_SANITIZER 1
#endif
#endif

namespace cmaps::test {

#if defined(CMAPS_TEST_ADDRESS_SANITIZER)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif

#if defined(CMAPS_TEST_THREAD_SANITIZER)
inline constexpr bool kThreadSanitizer = true;
#else
inline constexpr bool kThreadSanitizer = false;
#endif

// How many times a deadline is stretched. TSan: a build of server_test's collection
// took 134-250 s against the 120 s sized for Release (docs/SANITIZERS.md), and
// TSan's own guide puts its slowdown at 5-15x; ASan's guide puts its at about 2x.
inline constexpr int kSanitizerSlowdown = kThreadSanitizer    ? 10
                                          : kAddressSanitizer ? 3
                                                              : 1;

}  // namespace cmaps::test

#endif  // CMAPS_TESTS_TESTING_SANITIZERS_H_
