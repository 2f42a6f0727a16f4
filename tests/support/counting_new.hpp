// Allocation counting for the "allocates nothing" tests: linking counting_new.cpp into a test
// executable replaces the global operator new/delete (all the usual overloads) and, with glibc
// and no sanitizer, the malloc family (malloc, calloc, realloc, aligned_alloc, memalign,
// posix_memalign) by versions that count every allocation. Give each such test its own
// executable.
#pragma once

namespace rstep::test {

/// Number of allocations in this process so far: operator new calls and, where countsMalloc(),
/// malloc-family calls (thread-safe).
long allocationCount() noexcept;

/// Number of releases of a non-null pointer so far: operator delete and, where countsMalloc(),
/// free (a release is no more real-time safe than an allocation).
long releaseCount() noexcept;

/// Whether the malloc family is counted (glibc without a sanitizer; otherwise only operator
/// new is, as a sanitizer interposes malloc itself).
bool countsMalloc() noexcept;

}  // namespace rstep::test
