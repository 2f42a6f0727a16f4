#include "counting_new.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

// Where it is safe (glibc, no sanitizer: a sanitizer interposes malloc itself), the malloc
// family is replaced too and forwarded to glibc's __libc_* entry points, which its malloc and
// free are aliases of: Eigen allocates dynamic matrices with malloc, not with operator new.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || \
    __has_feature(thread_sanitizer)
#define RSTEP_TEST_SANITIZER 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RSTEP_TEST_SANITIZER 1
#endif
#if defined(__GLIBC__) && !defined(RSTEP_TEST_SANITIZER)
#define RSTEP_TEST_COUNT_MALLOC 1
#endif

namespace {

std::atomic<long> g_allocations{0};
std::atomic<long> g_releases{0};

void note() noexcept { g_allocations.fetch_add(1, std::memory_order_relaxed); }
void noteRelease(const void* p) noexcept {
  if (p != nullptr) g_releases.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

#ifdef RSTEP_TEST_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t size) noexcept;
void* __libc_calloc(std::size_t count, std::size_t size) noexcept;
void* __libc_realloc(void* p, std::size_t size) noexcept;
void* __libc_memalign(std::size_t align, std::size_t size) noexcept;
void __libc_free(void* p) noexcept;

void* malloc(std::size_t size) noexcept {
  note();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  note();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  note();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t align, std::size_t size) noexcept {
  note();
  return __libc_memalign(align, size);
}
void* memalign(std::size_t align, std::size_t size) noexcept {
  note();
  return __libc_memalign(align, size);
}
int posix_memalign(void** out, std::size_t align, std::size_t size) noexcept {
  note();
  if (align < sizeof(void*) || (align & (align - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(align, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) noexcept {
  noteRelease(p);
  __libc_free(p);
}
}
#endif

namespace {

// operator new counts once: underneath it calls glibc directly where malloc is counted.
void* rawAllocate(std::size_t size) noexcept {
#ifdef RSTEP_TEST_COUNT_MALLOC
  return __libc_malloc(size ? size : 1);
#else
  return std::malloc(size ? size : 1);
#endif
}

void* rawAllocateAligned(std::size_t size, std::size_t a) noexcept {
  const std::size_t rounded = size == 0 ? a : (size + a - 1) / a * a;  // aligned_alloc's rule
#ifdef RSTEP_TEST_COUNT_MALLOC
  return __libc_memalign(a, rounded);
#else
  return std::aligned_alloc(a, rounded);
#endif
}

void rawFree(void* p) noexcept {
  noteRelease(p);
#ifdef RSTEP_TEST_COUNT_MALLOC
  __libc_free(p);
#else
  std::free(p);
#endif
}

void* counted(std::size_t size) {
  note();
  if (void* p = rawAllocate(size)) return p;
  throw std::bad_alloc();
}

void* countedAligned(std::size_t size, std::align_val_t alignment) {
  note();
  if (void* p = rawAllocateAligned(size, static_cast<std::size_t>(alignment))) return p;
  throw std::bad_alloc();
}

}  // namespace

long rstep::test::allocationCount() noexcept { return g_allocations.load(); }
long rstep::test::releaseCount() noexcept { return g_releases.load(); }

bool rstep::test::countsMalloc() noexcept {
#ifdef RSTEP_TEST_COUNT_MALLOC
  return true;
#else
  return false;
#endif
}

void* operator new(std::size_t size) { return counted(size); }
void* operator new[](std::size_t size) { return counted(size); }
void* operator new(std::size_t size, std::align_val_t a) { return countedAligned(size, a); }
void* operator new[](std::size_t size, std::align_val_t a) { return countedAligned(size, a); }
void operator delete(void* p) noexcept { rawFree(p); }
void operator delete[](void* p) noexcept { rawFree(p); }
void operator delete(void* p, std::size_t) noexcept { rawFree(p); }
void operator delete[](void* p, std::size_t) noexcept { rawFree(p); }
void operator delete(void* p, std::align_val_t) noexcept { rawFree(p); }
void operator delete[](void* p, std::align_val_t) noexcept { rawFree(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { rawFree(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { rawFree(p); }
