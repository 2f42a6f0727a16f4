// Allocation counting for the "allocates nothing" tests: linking counting_new.cpp into a test
// executable replaces the global operator new/delete (all the usual overloads) by versions
// that count every allocation. Give each such test its own executable.
#pragma once

namespace rstep::test {

/// Number of operator new calls in this process so far (thread-safe).
long allocationCount() noexcept;

}  // namespace rstep::test
