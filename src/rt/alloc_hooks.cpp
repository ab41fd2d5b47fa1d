// lfc::rt_alloc_guard: the counting allocator. Linked (as object code) only into binaries that
// want allocation checks: tests and, optionally, the daemon. See lfc/rt/alloc_guard.hpp.
//
// Every replaced function counts, then forwards to glibc's own allocator through its exported
// __libc_* entry points (no dlsym, which could itself allocate). operator new calls __libc_malloc
// directly so one `new` counts once even though malloc is interposed too. Under ASan/TSan the
// sanitizer owns malloc, so only operator new/delete are replaced and they call malloc/free.
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

#include "lfc/rt/alloc_guard.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define LFC_ALLOC_HOOK_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define LFC_ALLOC_HOOK_MALLOC 0
#else
#define LFC_ALLOC_HOOK_MALLOC 1
#endif
#else
#define LFC_ALLOC_HOOK_MALLOC 1
#endif

namespace note = lfc::rt::alloc_guard::detail;

#if LFC_ALLOC_HOOK_MALLOC
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);
}

namespace {
void* raw_alloc(std::size_t size) noexcept { return __libc_malloc(size); }
void* raw_aligned(std::size_t alignment, std::size_t size) noexcept { return __libc_memalign(alignment, size); }
void raw_free(void* p) noexcept { __libc_free(p); }
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  note::note_allocation(size);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  note::note_allocation(n * size);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  note::note_allocation(size);
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t size) {
  note::note_allocation(size);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note::note_allocation(size);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  note::note_allocation(size);
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}
#else
namespace {
void* raw_alloc(std::size_t size) noexcept { return std::malloc(size); }
void* raw_aligned(std::size_t alignment, std::size_t size) noexcept {
  // aligned_alloc wants a size that is a multiple of the alignment.
  return std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
}
void raw_free(void* p) noexcept { std::free(p); }
}  // namespace
#endif

namespace {

void* counted_new(std::size_t size) noexcept {
  note::note_allocation(size);
  return raw_alloc(size == 0 ? 1 : size);
}

void* counted_new_aligned(std::size_t size, std::align_val_t alignment) noexcept {
  note::note_allocation(size);
  auto a = static_cast<std::size_t>(alignment);
  if (a < sizeof(void*)) a = sizeof(void*);
  return raw_aligned(a, size == 0 ? 1 : size);
}

void* new_or_throw(void* p) {
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

struct Installer {
  Installer() noexcept { note::mark_installed(LFC_ALLOC_HOOK_MALLOC != 0); }
};
const Installer installer;

}  // namespace

void* operator new(std::size_t size) { return new_or_throw(counted_new(size)); }
void* operator new[](std::size_t size) { return new_or_throw(counted_new(size)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_new(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_new(size); }
void* operator new(std::size_t size, std::align_val_t a) { return new_or_throw(counted_new_aligned(size, a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return new_or_throw(counted_new_aligned(size, a)); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_new_aligned(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_new_aligned(size, a);
}

void operator delete(void* p) noexcept { raw_free(p); }
void operator delete[](void* p) noexcept { raw_free(p); }
void operator delete(void* p, std::size_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::size_t) noexcept { raw_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { raw_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { raw_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { raw_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { raw_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { raw_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { raw_free(p); }
