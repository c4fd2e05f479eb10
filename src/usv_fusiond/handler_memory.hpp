#pragma once
// Memory for one outstanding asynchronous operation at a time (a session's read, its write), so
// that the command task does not allocate per operation: an Asio handler wrapped by bind_memory()
// gets its operation's storage here. A second operation while one is in flight, or one larger
// than the block, falls back to the heap.
#include <cstddef>
#include <new>
#include <utility>

namespace usv_fusiond {

class HandlerMemory {
 public:
  HandlerMemory() = default;
  HandlerMemory(const HandlerMemory&) = delete;
  HandlerMemory& operator=(const HandlerMemory&) = delete;

  void* allocate(std::size_t n) {
    if (!in_use_ && n <= sizeof storage_) {
      in_use_ = true;
      return storage_;
    }
    return ::operator new(n);
  }
  void deallocate(void* p) {
    if (p == storage_) in_use_ = false;
    else ::operator delete(p);
  }

 private:
  alignas(std::max_align_t) unsigned char storage_[1024];
  bool in_use_ = false;
};

template <class T> class HandlerAllocator {
 public:
  using value_type = T;
  explicit HandlerAllocator(HandlerMemory& m) noexcept : mem_(&m) {}
  template <class U> HandlerAllocator(const HandlerAllocator<U>& o) noexcept : mem_(o.mem_) {}
  T* allocate(std::size_t n) { return static_cast<T*>(mem_->allocate(sizeof(T) * n)); }
  void deallocate(T* p, std::size_t) noexcept { mem_->deallocate(p); }
  template <class U> bool operator==(const HandlerAllocator<U>& o) const noexcept { return mem_ == o.mem_; }
  template <class U> bool operator!=(const HandlerAllocator<U>& o) const noexcept { return mem_ != o.mem_; }

 private:
  template <class> friend class HandlerAllocator;
  HandlerMemory* mem_;
};

/// A handler whose associated allocator is `mem` (Asio finds get_allocator()).
template <class Handler> class MemoryBoundHandler {
 public:
  using allocator_type = HandlerAllocator<Handler>;
  MemoryBoundHandler(HandlerMemory& mem, Handler h) : mem_(mem), h_(std::move(h)) {}
  allocator_type get_allocator() const noexcept { return allocator_type(mem_); }
  template <class... Args> void operator()(Args&&... args) { h_(std::forward<Args>(args)...); }

 private:
  HandlerMemory& mem_;
  Handler h_;
};

template <class Handler> MemoryBoundHandler<std::decay_t<Handler>> bind_memory(HandlerMemory& mem, Handler&& h) {
  return MemoryBoundHandler<std::decay_t<Handler>>(mem, std::forward<Handler>(h));
}

}  // namespace usv_fusiond
