// The program's operator new, for the programs that link mimalloc (blockrun and the benchmarks:
// CMakeLists.txt, blockrun_use_program_allocator).
//
// mimalloc replaces malloc and operator new alike, but its operator new aborts when memory runs
// out: it is built as C, and finds no new-handler to call. blockrun refuses that instead, with a
// message, keeping the logs written so far (std::bad_alloc, engine/error.cpp), as it does with
// the standard library's operator new. So the program defines the throwing forms itself, as the
// standard allows, taking memory from malloc (mimalloc's): the new-handler is called until it
// gives up, then std::bad_alloc is thrown. The nothrow forms and every operator delete stay
// mimalloc's, which free what its malloc gave.
#include <cstdlib>
#include <new>

namespace {

void* allocate(std::size_t size) {
  for (;;) {
    if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
    const std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

void* allocate_aligned(std::size_t size, std::align_val_t alignment) {
  const auto align = static_cast<std::size_t>(alignment);
  const std::size_t rounded = (size == 0 ? 1 : size + align - 1) / align * align;  // aligned_alloc's rule
  if (rounded < size) throw std::bad_alloc();  // the rounding overflowed
  for (;;) {
    if (void* p = std::aligned_alloc(align, rounded)) return p;
    const std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

}  // namespace

void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void* operator new(std::size_t size, std::align_val_t alignment) { return allocate_aligned(size, alignment); }
void* operator new[](std::size_t size, std::align_val_t alignment) { return allocate_aligned(size, alignment); }
