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

template <class T>
class BigArray {
 public:
  BigArray() = default;
  explicit BigArray(std::size_t size) : size_(size) {
    constexpr std::size_t kHuge = std::size_t(2) << 20;
    const std::size_t bytes = (size * sizeof(T) + kHuge - 1) / kHuge * kHuge;
    if (bytes == 0) return;
    void* p = std::aligned_alloc(kHuge, bytes);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, bytes, MADV_HUGEPAGE);  // advice only: without THP the array works as well
#endif
    data_.reset(static_cast<T*>(p));
  }

  T* data() { return data_.get(); }
  const T* data() const { return data_.get(); }
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T[], Free> data_;
  std::size_t size_ = 0;
};

}  // namespace valo::scene
