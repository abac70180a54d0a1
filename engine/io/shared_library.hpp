// A library opened the first time it is used (dlopen), not linked, so that the programs that never
// use it do not pay for loading it and what it brings (matio and HDF5's forty libraries, cairo and
// X11's). Its functions are bound by name into a table of function pointers.
#pragma once

#include <dlfcn.h>

#include <string>
#include <type_traits>

#include "engine/error.hpp"

namespace blockrun {

class SharedLibrary {
 public:
  // Opens the library at `path`; refuses with "cannot load <what>: <the loader's reason>" and the
  // hint `install`. The library stays open for the life of the process.
  SharedLibrary(const char* path, const std::string& what, const std::string& install) : what_(what) {
    handle_ = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!handle_) throw Error("cannot load " + what + ": " + dlerror(), Where{}, install);
  }

  // Binds `function` to the library's symbol `name`; refuses a library that lacks it.
  template <class F>
  void bind(F& function, const char* name) const {
    function = reinterpret_cast<std::remove_reference_t<F>>(dlsym(handle_, name));
    if (!function) throw Error(what_ + " lacks " + name, Where{});
  }

 private:
  void* handle_ = nullptr;
  std::string what_;
};

}  // namespace blockrun
