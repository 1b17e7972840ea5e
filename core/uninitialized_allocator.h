// An allocator whose containers leave new elements of trivial types uninitialised, for buffers
// that are resized up to make room and then written before they are read: std::vector's
// resize() would first fill that room with zeros (the packet traversal's cut and frontier grew
// by about 200 bytes per node visit, all zeroed and then overwritten).
// Elements constructed with arguments are constructed as usual.
#pragma once

#include <memory>
#include <new>
#include <type_traits>
#include <utility>

namespace pbgi {

template <class T>
class UninitializedAllocator : public std::allocator<T> {
 public:
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}

  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;  // default-initialised: no zeros for trivial types
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T, class U>
bool operator==(const UninitializedAllocator<T>&, const UninitializedAllocator<U>&) noexcept {
  return true;
}

}  // namespace pbgi
