// The largest single allocation a piece of code makes, for tests that check a reader
// sizes nothing from a count it has not checked. Linking cmaps::largest_allocation
// replaces the global operator new of the test binary (one binary, one replacement), so
// it is a library of its own, not a part of cmaps::testing.
#ifndef CMAPS_TESTS_TESTING_LARGEST_ALLOCATION_H_
#define CMAPS_TESTS_TESTING_LARGEST_ALLOCATION_H_

#include <cstddef>
#include <functional>

namespace cmaps::test {

// Runs `work` and returns the largest size passed to operator new (any form but the
// aligned ones) while it ran.
size_t LargestAllocationDuring(const std::function<void()>& work);

}  // namespace cmaps::test

#endif  // CMAPS_TESTS_TESTING_LARGEST_ALLOCATION_H_
