// The allocation counter of the "allocates nothing" tests sees what they must catch: operator
// new, the malloc family, and Eigen's dynamic matrices (which Eigen allocates with malloc).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdlib>
#include <memory>
#include <vector>

#include "counting_new.hpp"

namespace rstep::test {
namespace {

template <class T>
void escape(T* p) {
  asm volatile("" : : "g"(p) : "memory");
}

TEST(AllocationCounter, SeesOperatorNew) {
  // The same calls once before counting: a first call may bind its symbol lazily, and the
  // dynamic loader's own allocations would be counted (seen once in a parallel ctest run).
  {
    auto w = std::make_unique<int>(0);
    escape(w.get());
    std::vector<double> wv(10);
    escape(wv.data());
  }
  const long before = allocationCount();
  auto p = std::make_unique<int>(3);
  escape(p.get());
  std::vector<double> v(10);
  escape(v.data());
  EXPECT_EQ(allocationCount() - before, 2);
  const long released = releaseCount();
  p.reset();
  std::vector<double>().swap(v);
  EXPECT_EQ(releaseCount() - released, 2);
}

TEST(AllocationCounter, SeesTheMallocFamilyAndEigensDynamicMatrices) {
  if (!countsMalloc()) GTEST_SKIP() << "malloc is the sanitizer's here: only operator new counts";
  long before = allocationCount();
  void* p = std::malloc(64);
  escape(p);
  void* q = std::calloc(4, 16);
  escape(q);
  p = std::realloc(p, 128);
  escape(p);
  void* a = std::aligned_alloc(64, 128);
  escape(a);
  const long released = releaseCount();
  std::free(p);
  std::free(q);
  std::free(a);
  EXPECT_EQ(allocationCount() - before, 4);
  EXPECT_EQ(releaseCount() - released, 3);

  before = allocationCount();
  Eigen::VectorXd x = Eigen::VectorXd::Ones(100);
  escape(x.data());
  EXPECT_GE(allocationCount() - before, 1);
}

TEST(AllocationCounter, FixedSizeEigenAllocatesNothing) {
  const long before = allocationCount();
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity() * 2.0;
  Eigen::Vector3d v = m * Eigen::Vector3d::Ones();
  escape(v.data());
  EXPECT_EQ(allocationCount() - before, 0);
}

}  // namespace
}  // namespace rstep::test
