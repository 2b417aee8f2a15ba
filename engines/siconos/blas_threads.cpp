#include "blas_threads.hpp"

#include <dlfcn.h>

#include <mutex>

namespace whirlbench::engines::siconos {

int use_one_blas_thread() {
  static std::once_flag once;
  static int set = 0;
  std::call_once(once, [] {
    for (const char* lib : {"libopenblas.so.0", "libblas.so.3", "liblapack.so.3"}) {
      // RTLD_NOLOAD: only a library Siconos already brought in (the plugin is loaded with
      // RTLD_LOCAL, so its dependencies are not in the global scope dlsym(RTLD_DEFAULT) sees).
      void* handle = dlopen(lib, RTLD_LAZY | RTLD_NOLOAD);
      if (handle == nullptr) continue;
      using SetThreads = void (*)(int);
      auto fn = reinterpret_cast<SetThreads>(dlsym(handle, "openblas_set_num_threads"));
      if (fn != nullptr) {
        fn(1);
        ++set;
      }
      dlclose(handle);  // balances the NOLOAD reference; the library stays loaded
    }
  });
  return set;
}

}  // namespace whirlbench::engines::siconos
