#pragma once
// Counts heap allocations of the calling thread while armed: every global operator new (all
// forms: std::vector, std::string, std::map, Simbody) and every malloc, calloc, realloc,
// posix_memalign, aligned_alloc and memalign call (Eigen allocates with malloc, C code too).
// A test binary gets the counting versions by linking walk_alloc_counter (an object library:
// its definitions replace the C++ runtime's and interpose glibc's, which they call through
// __libc_malloc and friends). Allocations of other threads are not counted.
//
// WALK_ALLOC_TRACE=N (environment): the first N allocations counted outside Simbody print a
// backtrace on stderr (run under the environment variable to find where a loop allocates).

#include <cstdint>

namespace walk::testing {

/// Allocations seen, by kind. new_calls counts operator new; malloc_calls the C allocation
/// functions called directly (operator new's own malloc is not counted twice).
struct AllocationCount {
  std::uint64_t new_calls = 0;
  std::uint64_t malloc_calls = 0;
  std::uint64_t bytes = 0;
  /// Of these, the ones called from Simbody's own libraries (libSimTK*: its kinematics and
  /// integrator allocate internally); allocations by Simbody templates our code instantiates
  /// count as ours.
  std::uint64_t in_simbody = 0;
  std::uint64_t total() const { return new_calls + malloc_calls; }
  /// The allocations that are not Simbody's.
  std::uint64_t outsideSimbody() const { return total() - in_simbody; }
  AllocationCount& operator+=(const AllocationCount& o) {
    new_calls += o.new_calls;
    malloc_calls += o.malloc_calls;
    bytes += o.bytes;
    in_simbody += o.in_simbody;
    return *this;
  }
};

/// Counts the calling thread's allocations from construction to destruction into `into` (added
/// to what it holds). Scopes do not nest: an inner one stops the outer one's counting.
class CountAllocations {
 public:
  explicit CountAllocations(AllocationCount& into);
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;

 private:
  AllocationCount& into_;
};

}  // namespace walk::testing
