#pragma once
// A thread-local pool of aligned buffers in power-of-two size classes. Tensors take their storage
// from it and give it back, so a training step or an inference frame reuses the pages of the last
// one instead of touching fresh memory (about 10 us per 4 KiB page on these machines).
#include <array>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace smf {

class BufferPool {
 public:
  static constexpr std::size_t kAlignment = 64;  // one cache line, an AVX-512 register
  static constexpr std::size_t kMinBytes = 64;

  static BufferPool& local() {
    thread_local BufferPool pool;
    return pool;
  }

  ~BufferPool() { release_cached(); }

  // A block of at least `bytes`; `size_class` receives what release() needs back.
  void* allocate(std::size_t bytes, int& size_class) {
    size_class = class_of(bytes);
    auto& list = free_[size_class];
    if (!list.empty()) {
      void* p = list.back();
      list.pop_back();
      cached_bytes_ -= class_bytes(size_class);
      return p;
    }
    void* p = std::aligned_alloc(kAlignment, class_bytes(size_class));
    if (!p) throw std::bad_alloc();
    ++fresh_allocations_;
    fresh_bytes_ += class_bytes(size_class);
    return p;
  }

  void release(void* p, int size_class) {
    std::size_t b = class_bytes(size_class);
    if (cached_bytes_ + b > max_cached_bytes_) {
      std::free(p);
      return;
    }
    free_[size_class].push_back(p);
    cached_bytes_ += b;
  }

  // Returns every cached block to the system.
  void release_cached() {
    for (auto& list : free_) {
      for (void* p : list) std::free(p);
      list.clear();
    }
    cached_bytes_ = 0;
  }

  std::size_t cached_bytes() const { return cached_bytes_; }
  // Blocks and bytes taken from the system so far (a steady loop should stop adding to these).
  std::size_t fresh_allocations() const { return fresh_allocations_; }
  std::size_t fresh_bytes() const { return fresh_bytes_; }
  void set_max_cached_bytes(std::size_t b) { max_cached_bytes_ = b; }

 private:
  static int class_of(std::size_t bytes) {
    int c = 0;
    while (class_bytes(c) < bytes) ++c;
    return c;
  }
  static std::size_t class_bytes(int c) { return kMinBytes << c; }

  std::array<std::vector<void*>, 48> free_;
  std::size_t cached_bytes_ = 0;
  std::size_t fresh_allocations_ = 0, fresh_bytes_ = 0;
  std::size_t max_cached_bytes_ = std::size_t(4) << 30;
};

}  // namespace smf
