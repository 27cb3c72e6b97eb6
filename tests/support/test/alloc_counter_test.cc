// The allocation counter sees what the loops' checks rely on it to see: std::vector growth, a
// long std::string, a map insertion, an Eigen dynamic vector (malloc), a realloc; and nothing for
// work on buffers already sized, or for another thread's allocations.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdlib>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/alloc_counter.hpp"

namespace walk::testing {
namespace {

TEST(AllocCounter, SeesEveryKindOfHeapAllocation) {
  std::vector<double> v;
  std::string s;
  std::map<int, int> m;
  Eigen::VectorXd e;
  AllocationCount c_vec, c_str, c_map, c_eigen, c_realloc;
  {
    CountAllocations c(c_vec);
    v.push_back(1.0);
  }
  {
    CountAllocations c(c_str);
    s = "a string longer than the small-string buffer";
  }
  {
    CountAllocations c(c_map);
    m[3] = 4;
  }
  {
    CountAllocations c(c_eigen);
    e.resize(100);
  }
  void* p = std::malloc(8);
  {
    CountAllocations c(c_realloc);
    p = std::realloc(p, 1 << 20);
  }
  std::free(p);
  EXPECT_EQ(c_vec.new_calls, 1u);
  EXPECT_EQ(c_str.new_calls, 1u);
  EXPECT_EQ(c_map.new_calls, 1u);
  EXPECT_EQ(c_eigen.malloc_calls, 1u);
  EXPECT_EQ(c_eigen.bytes, 800u);
  EXPECT_EQ(c_realloc.malloc_calls, 1u);
}

TEST(AllocCounter, CountsNothingOnSizedBuffersOrOtherThreads) {
  std::vector<double> v;
  v.reserve(16);
  Eigen::VectorXd e(16);
  AllocationCount count;
  std::thread other;
  {
    CountAllocations c(count);
    for (int i = 0; i < 16; ++i) v.push_back(i);
    e.setConstant(2.0);
    e = 2.0 * e;
  }
  {
    // A thread started outside the scope allocates inside it: not this thread's.
    std::vector<int> w;
    other = std::thread([&w] { w.resize(1000); });
    CountAllocations c(count);
    other.join();
  }
  EXPECT_EQ(count.total(), 0u);
  AllocationCount accumulated;
  for (int i = 0; i < 3; ++i) {
    CountAllocations c(accumulated);
    std::vector<int> w(10);
  }
  EXPECT_EQ(accumulated.new_calls, 3u) << "scopes add to what the count holds";
}

}  // namespace
}  // namespace walk::testing
