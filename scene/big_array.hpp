#pragma once
// Arrays of tens of megabytes (image planes, error maps): left uninitialized, since every element
// is written before it is read, 2 MiB-aligned and advised to use transparent huge pages, so that
// touching them costs one page fault per 2 MiB rather than per 4 KiB.

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace valo::scene {

// Memory for large arrays: blocks of 2 MiB and more are 2 MiB-aligned and advised to use
// transparent huge pages; smaller ones come from operator new.
inline void* allocateBig(std::size_t bytes) {
  constexpr std::size_t kHuge = std::size_t(2) << 20;
  if (bytes < kHuge) return ::operator new(bytes);
  const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
  void* p = std::aligned_alloc(kHuge, rounded);
  if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without THP the memory works as well
#endif
  return p;
}
inline void freeBig(void* p, std::size_t bytes) {
  if (bytes < (std::size_t(2) << 20))
    ::operator delete(p);
  else
    std::free(p);
}

// A std::allocator for containers of image size (scene::Image's pixels).
template <class T>
struct BigAllocator {
  using value_type = T;
  BigAllocator() = default;
  template <class U>
  BigAllocator(const BigAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(allocateBig(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) { freeBig(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const BigAllocator<U>&) const {
    return true;
  }
};

template <class T>
class BigArray {
 public:
  BigArray() = default;
  explicit BigArray(std::size_t size)
      : size_(size), data_(size ? static_cast<T*>(allocateBig(size * sizeof(T))) : nullptr, Free{size}) {}

  T* data() { return data_.get(); }
  const T* data() const { return data_.get(); }
  std::size_t size() const { return size_; }
  T* begin() { return data(); }
  T* end() { return data() + size_; }
  const T* begin() const { return data(); }
  const T* end() const { return data() + size_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  struct Free {
    std::size_t size = 0;
    void operator()(T* p) const { freeBig(p, size * sizeof(T)); }
  };
  std::size_t size_ = 0;
  std::unique_ptr<T[], Free> data_;
};

}  // namespace valo::scene
