// Replaces malloc and its family (operator new lands here too) and interposes the pthread lock
// calls, to count what real-time cycles call (rt::in_cycle()). glibc's own allocator does the
// work (__libc_*); the lock calls go on to the real ones found with dlsym. Linked as an object
// library into vfreg-robot and the real-time tests; never into sanitizer builds.

#include <dlfcn.h>
#include <errno.h>
#include <pthread.h>

#include <cstddef>

#include "vfreg/robot/rt/cycle_guard.hpp"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace vfreg::robot::rt {
bool hooks_installed() {
  return true;
}
}  // namespace vfreg::robot::rt

namespace {

inline void note_allocation() {
  if (vfreg::robot::rt::in_cycle()) vfreg::robot::rt::count_allocation();
}
inline void note_lock() {
  if (vfreg::robot::rt::in_cycle()) vfreg::robot::rt::count_lock();
}

template <class F>
F real(F& slot, const char* name) {
  if (!slot) slot = reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
  return slot;
}

using MutexFn = int (*)(pthread_mutex_t*);
using RwFn = int (*)(pthread_rwlock_t*);
using SpinFn = int (*)(pthread_spinlock_t*);
MutexFn g_mutex_lock = nullptr, g_mutex_trylock = nullptr;
RwFn g_rdlock = nullptr, g_wrlock = nullptr;
SpinFn g_spin_lock = nullptr;

__attribute__((constructor(101))) void resolve_locks() {
  real(g_mutex_lock, "pthread_mutex_lock");
  real(g_mutex_trylock, "pthread_mutex_trylock");
  real(g_rdlock, "pthread_rwlock_rdlock");
  real(g_wrlock, "pthread_rwlock_wrlock");
  real(g_spin_lock, "pthread_spin_lock");
}

}  // namespace

extern "C" {

void* malloc(std::size_t n) {
  note_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  note_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  note_allocation();
  return __libc_realloc(p, n);
}
void free(void* p) {
  __libc_free(p);
}
void* memalign(std::size_t align, std::size_t n) {
  note_allocation();
  return __libc_memalign(align, n);
}
void* aligned_alloc(std::size_t align, std::size_t n) {
  note_allocation();
  return __libc_memalign(align, n);
}
int posix_memalign(void** out, std::size_t align, std::size_t n) {
  note_allocation();
  if (align < sizeof(void*) || (align & (align - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(align, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}

int pthread_mutex_lock(pthread_mutex_t* m) {
  note_lock();
  return real(g_mutex_lock, "pthread_mutex_lock")(m);
}
int pthread_mutex_trylock(pthread_mutex_t* m) {
  note_lock();
  return real(g_mutex_trylock, "pthread_mutex_trylock")(m);
}
int pthread_rwlock_rdlock(pthread_rwlock_t* l) {
  note_lock();
  return real(g_rdlock, "pthread_rwlock_rdlock")(l);
}
int pthread_rwlock_wrlock(pthread_rwlock_t* l) {
  note_lock();
  return real(g_wrlock, "pthread_rwlock_wrlock")(l);
}
int pthread_spin_lock(pthread_spinlock_t* l) {
  note_lock();
  return real(g_spin_lock, "pthread_spin_lock")(l);
}

}  // extern "C"
