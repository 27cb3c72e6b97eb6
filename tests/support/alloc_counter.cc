// The counting allocation functions of alloc_counter.hpp. operator new and the C allocation
// functions go straight to glibc's allocator (__libc_malloc, __libc_memalign, ...), so memory
// from either is freed by glibc's free, which is not replaced.
#include "tests/support/alloc_counter.hpp"

#include <cerrno>
#include <cstdint>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <link.h>
#include <execinfo.h>
#include <new>
#include <unistd.h>

extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t n);
void* __libc_memalign(std::size_t alignment, std::size_t n);
void* __libc_valloc(std::size_t n);
void* __libc_pvalloc(std::size_t n);
void __libc_free(void* p);
}

namespace {

enum class Kind { kNew, kMalloc };

// Per thread: static TLS in the executable, reached without allocating.
thread_local bool armed = false;
thread_local walk::testing::AllocationCount counted;

int traceBudget() {
  static const int budget = [] {
    const char* s = std::getenv("WALK_ALLOC_TRACE");
    return s != nullptr ? std::atoi(s) : 0;
  }();
  return budget;
}
int traced = 0;

// The code of Simbody's libraries (libSimTK*): address ranges of their loaded segments, found
// once before the first count (the libraries are linked, so they do not move).
struct Range {
  std::uintptr_t begin = 0, end = 0;
};
Range simbody_code[32];
int simbody_ranges = 0;

void findSimbody() {
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void*) -> int {
        if (info->dlpi_name == nullptr || std::strstr(info->dlpi_name, "libSimTK") == nullptr) return 0;
        for (int i = 0; i < info->dlpi_phnum && simbody_ranges < 32; ++i) {
          const ElfW(Phdr)& ph = info->dlpi_phdr[i];
          if (ph.p_type != PT_LOAD || (ph.p_flags & PF_X) == 0) continue;
          const std::uintptr_t b = info->dlpi_addr + ph.p_vaddr;
          simbody_code[simbody_ranges++] = Range{b, b + ph.p_memsz};
        }
        return 0;
      },
      nullptr);
}

bool inSimbody(const void* caller) {
  const auto a = reinterpret_cast<std::uintptr_t>(caller);
  for (int i = 0; i < simbody_ranges; ++i)
    if (a >= simbody_code[i].begin && a < simbody_code[i].end) return true;
  return false;
}

void note(Kind kind, std::size_t n, const void* caller) {
  if (!armed) return;
  const bool simbody = inSimbody(caller);
  if (simbody) ++counted.in_simbody;
  if (kind == Kind::kNew) {
    ++counted.new_calls;
  } else {
    ++counted.malloc_calls;
  }
  counted.bytes += n;
  if (!simbody && traced < traceBudget()) {
    // backtrace() may allocate on its first call (it loads the unwinder): not counted.
    armed = false;
    ++traced;
    char head[96];
    const int len = snprintf(head, sizeof head, "--- allocation %d of %zu bytes (%s) while counting:\n", traced, n,
                             kind == Kind::kNew ? "operator new" : "malloc family");
    if (len > 0) (void)!write(2, head, static_cast<std::size_t>(len));
    void* frames[48];
    const int depth = backtrace(frames, 48);
    backtrace_symbols_fd(frames, depth, 2);
    armed = true;
  }
}

void* newOrThrow(std::size_t n, const void* caller) {
  note(Kind::kNew, n, caller);
  void* p = __libc_malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* newAlignedOrThrow(std::size_t n, std::align_val_t a, const void* caller) {
  note(Kind::kNew, n, caller);
  void* p = __libc_memalign(static_cast<std::size_t>(a), n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

namespace walk::testing {

CountAllocations::CountAllocations(AllocationCount& into) : into_(into) {
  static const bool found = (findSimbody(), true);
  (void)found;
  counted = AllocationCount{};
  armed = true;
}
CountAllocations::~CountAllocations() {
  armed = false;
  into_ += counted;
}

}  // namespace walk::testing

// The C allocation functions (glibc allows the application to interpose them).
extern "C" {
void* malloc(std::size_t n) noexcept {
  note(Kind::kMalloc, n, __builtin_return_address(0));
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  note(Kind::kMalloc, n * size, __builtin_return_address(0));
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) noexcept {
  if (n > 0) note(Kind::kMalloc, n, __builtin_return_address(0));
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) noexcept {
  note(Kind::kMalloc, n, __builtin_return_address(0));
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  note(Kind::kMalloc, n, __builtin_return_address(0));
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  note(Kind::kMalloc, n, __builtin_return_address(0));
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void* valloc(std::size_t n) noexcept {
  note(Kind::kMalloc, n, __builtin_return_address(0));
  return __libc_valloc(n);
}
void* pvalloc(std::size_t n) noexcept {
  note(Kind::kMalloc, n, __builtin_return_address(0));
  return __libc_pvalloc(n);
}
}

// The global operator new and delete, every form.
void* operator new(std::size_t n) { return newOrThrow(n, __builtin_return_address(0)); }
void* operator new[](std::size_t n) { return newOrThrow(n, __builtin_return_address(0)); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note(Kind::kNew, n, __builtin_return_address(0));
  return __libc_malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  note(Kind::kNew, n, __builtin_return_address(0));
  return __libc_malloc(n == 0 ? 1 : n);
}
void* operator new(std::size_t n, std::align_val_t a) { return newAlignedOrThrow(n, a, __builtin_return_address(0)); }
void* operator new[](std::size_t n, std::align_val_t a) { return newAlignedOrThrow(n, a, __builtin_return_address(0)); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  note(Kind::kNew, n, __builtin_return_address(0));
  return __libc_memalign(static_cast<std::size_t>(a), n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  note(Kind::kNew, n, __builtin_return_address(0));
  return __libc_memalign(static_cast<std::size_t>(a), n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
