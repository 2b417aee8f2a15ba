#include "whirlbench/engines/registry.hpp"

#include <dlfcn.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <system_error>

#include "whirlbench/core/errors.hpp"
#include "whirlbench/engines/plugin.hpp"

#ifndef WHIRLBENCH_PLUGIN_BUILD_DIR
#define WHIRLBENCH_PLUGIN_BUILD_DIR ""
#endif
#ifndef WHIRLBENCH_PLUGIN_INSTALL_RELDIR
#define WHIRLBENCH_PLUGIN_INSTALL_RELDIR "lib/whirlbench/plugins"
#endif
#ifndef WHIRLBENCH_INSTALL_PREFIX
#define WHIRLBENCH_INSTALL_PREFIX ""
#endif

namespace whirlbench::engines {
namespace fs = std::filesystem;

namespace {

// A plugin file: "<anything>whirlbench_engine_<name>.so" (CMake names modules lib<target>.so).
bool is_plugin_file(const fs::path& p) {
  const std::string file = p.filename().string();
  const std::string tag = "whirlbench_engine_";
  const std::string ext = ".so";
  if (file.size() < tag.size() + ext.size() + 1) return false;
  if (file.compare(file.size() - ext.size(), ext.size(), ext) != 0) return false;
  const auto at = file.find(tag);
  return at != std::string::npos && at + tag.size() < file.size() - ext.size();
}

std::vector<std::string> split_path_list(const char* value) {
  std::vector<std::string> out;
  if (value == nullptr) return out;
  std::string s(value);
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = std::min(s.find(':', start), s.size());
    if (end > start) out.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

// The directory of the running executable (/proc/self/exe), or empty if unknown.
fs::path executable_directory() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return exe.parent_path();
}

// Normalised form used to skip a directory met twice in the search path.
std::string directory_key(const std::string& dir) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(fs::path(dir), ec);
  return ec ? fs::path(dir).lexically_normal().string() : canonical.string();
}

// Seconds a plugin's probe may take (WHIRLBENCH_PLUGIN_TIMEOUT, default 10: loading the
// largest engine here takes well under a second).
double probe_timeout_s() {
  const char* v = std::getenv("WHIRLBENCH_PLUGIN_TIMEOUT");
  if (v != nullptr) {
    char* end = nullptr;
    const double t = std::strtod(v, &end);
    if (end != v && t > 0.0 && t <= 3600.0) return t;
  }
  return 10.0;
}

// Loads `file` in a child process (dlopen, the entry point, the descriptor, create(), info(),
// destroy()) and reports how the child ended: "" when it finished, else "crashed (signal N,
// NAME)", "timed out after T s" or "exited with status N". A plugin that crashes or hangs while
// loaded is thereby named, and never loaded into this process. Results are cached per process by
// path, size and modification time (every Registry of a process probes a file once).
// A file's size and modification time ("" if it cannot be read): a probe holds for one stamp.
std::string file_stamp(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "";
  return std::to_string(st.st_size) + ":" + std::to_string(st.st_mtim.tv_sec) + "." +
         std::to_string(st.st_mtim.tv_nsec);
}

std::string probe_in_child(const fs::path& file, const std::string& stamp) {
  const std::string key = file.string();
  static std::mutex mutex;
  static std::map<std::string, std::pair<std::string, std::string>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  const auto hit = cache.find(key);
  if (hit != cache.end() && hit->second.first == stamp) return hit->second.second;

  int fds[2];
  if (::pipe(fds) != 0) return "";  // no probe possible: load in-process as before
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return "";
  }
  if (pid == 0) {
    ::close(fds[0]);
    ::signal(SIGALRM, SIG_DFL);
    void* handle = ::dlopen(key.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle != nullptr) {
      void* symbol = ::dlsym(handle, kPluginEntryPoint);
      if (symbol != nullptr) {
        try {
          const PluginDescriptor* d = reinterpret_cast<PluginEntryPoint>(symbol)();
          if (d != nullptr && d->abi_version == kPluginAbiVersion && d->name != nullptr &&
              d->name[0] != '\0' && d->create != nullptr && d->destroy != nullptr) {
            Engine* e = d->create();
            if (e != nullptr) {
              (void)e->info();
              d->destroy(e);
            }
          }
        } catch (...) {
          // Exceptions are reported by the in-process load, which catches them.
        }
      }
    }
    const char done = 'k';
    (void)!::write(fds[1], &done, 1);
    ::_exit(0);
  }
  ::close(fds[1]);
  const double timeout = probe_timeout_s();
  const auto start = std::chrono::steady_clock::now();
  bool finished = false;
  while (!finished) {
    const double left =
        timeout - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (left <= 0.0) break;
    pollfd p{fds[0], POLLIN, 0};
    const int n = ::poll(&p, 1, static_cast<int>(left * 1000.0) + 1);
    if (n < 0 && errno == EINTR) continue;
    finished = n != 0;  // a byte, or the pipe closed by the child's death
  }
  ::close(fds[0]);
  std::string result;
  int status = 0;
  if (!finished) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    char buf[64];
    std::snprintf(buf, sizeof buf, "timed out after %g s", timeout);
    result = buf;
  } else {
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFSIGNALED(status)) {
      result = "crashed (signal " + std::to_string(WTERMSIG(status)) + ", " +
               ::strsignal(WTERMSIG(status)) + ")";
    } else if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
      result = "exited with status " + std::to_string(WEXITSTATUS(status));
    }
  }
  cache[key] = {stamp, result};
  return result;
}

}  // namespace

struct Registry::Impl {
  struct Loaded {
    const PluginDescriptor* descriptor = nullptr;
    std::size_t record = 0;  // index into records
    std::string stamp;       // the file's when it was probed
  };
  std::vector<PluginRecord> records;
  std::map<std::string, Loaded> engines;
  // from_accepted: engines whose files are loaded when first asked for (name -> file).
  std::map<std::string, AcceptedPlugin> deferred;
  std::vector<std::string> order;  // engine names in discovery order (loaded or deferred)
  std::vector<std::string> directories;
  std::mutex mutex;  // guards the loading of deferred engines

  void scan(const std::vector<std::string>& dirs);
  // Probes `file` in a child unless its stamp is `probed_stamp`, then loads it here.
  void load(const fs::path& file, const std::string& probed_stamp = "");
  // The loaded engine `name`, loading a deferred one first; throws InvalidParameter if unknown
  // or if its file fails to load.
  const Loaded& find(const std::string& name);
};

void Registry::Impl::scan(const std::vector<std::string>& dirs) {
  std::vector<std::string> seen;
  for (const auto& dir : dirs) {
    if (dir.empty()) continue;
    const std::string key = directory_key(dir);
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
    seen.push_back(key);
    directories.push_back(dir);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      std::error_code fec;
      if (is_plugin_file(it->path()) && !fs::is_directory(it->path(), fec)) {
        files.push_back(it->path());
      }
    }
    std::sort(files.begin(), files.end());  // a deterministic order within a directory
    for (const auto& f : files) load(f);
  }
}

void Registry::Impl::load(const fs::path& file, const std::string& probed_stamp) {
  PluginRecord rec;
  rec.path = file.string();
  const std::string stamp = file_stamp(rec.path);
  // Probed in a child first (unless another process probed this very file): a plugin that
  // crashes or hangs there is never loaded here.
  if (probed_stamp.empty() || stamp != probed_stamp) {
    const std::string probe = probe_in_child(file, stamp);
    if (!probe.empty()) {
      rec.error = "failed to load: " + probe;
      records.push_back(std::move(rec));
      return;
    }
  }
  // Handles are never closed: engines created from a plugin may outlive any Registry, and the
  // modules hold code that a live engine's vtable points into.
  void* handle = ::dlopen(rec.path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* err = ::dlerror();
    rec.error = std::string("dlopen failed: ") + (err != nullptr ? err : "unknown error");
    records.push_back(std::move(rec));
    return;
  }
  ::dlerror();
  void* symbol = ::dlsym(handle, kPluginEntryPoint);
  if (symbol == nullptr) {
    const char* err = ::dlerror();
    rec.error = std::string("no entry point '") + kPluginEntryPoint +
                "': " + (err != nullptr ? err : "symbol is null");
    records.push_back(std::move(rec));
    return;
  }
  auto entry = reinterpret_cast<PluginEntryPoint>(symbol);
  const PluginDescriptor* descriptor = nullptr;
  try {
    descriptor = entry();
  } catch (const std::exception& e) {
    rec.error = std::string("entry point threw: ") + e.what();
  } catch (...) {
    rec.error = "entry point threw a non-standard exception";
  }
  if (descriptor == nullptr) {
    if (rec.error.empty()) rec.error = "entry point returned no descriptor";
    records.push_back(std::move(rec));
    return;
  }
  if (descriptor->abi_version != kPluginAbiVersion) {
    rec.name = descriptor->name != nullptr ? descriptor->name : "";
    rec.error = "plugin ABI version " + std::to_string(descriptor->abi_version) +
                ", this whirlbench expects " + std::to_string(kPluginAbiVersion) +
                " (rebuild the plugin against this whirlbench)";
    records.push_back(std::move(rec));
    return;
  }
  if (descriptor->name == nullptr || descriptor->name[0] == '\0' || descriptor->create == nullptr ||
      descriptor->destroy == nullptr) {
    rec.error = "descriptor incomplete (needs a name, create and destroy)";
    records.push_back(std::move(rec));
    return;
  }
  rec.name = descriptor->name;
  // Ask an instance for its info; a plugin that cannot create an engine is recorded as failed.
  try {
    Engine* engine = descriptor->create();
    if (engine == nullptr) {
      rec.error = "create() returned null";
    } else {
      try {
        rec.info = engine->info();
      } catch (const std::exception& e) {
        rec.error = std::string("info() threw: ") + e.what();
      }
      descriptor->destroy(engine);
    }
  } catch (const std::exception& e) {
    rec.error = std::string("create() threw: ") + e.what();
  } catch (...) {
    rec.error = "create() threw a non-standard exception";
  }
  if (rec.error.empty() && rec.info.name != rec.name) {
    rec.error =
        "descriptor name '" + rec.name + "' differs from info().name '" + rec.info.name + "'";
  }
  if (rec.error.empty() && rec.info.variants.empty()) {
    rec.error = "info() declares no variant (EngineInfo::variants needs at least one)";
  }
  if (rec.error.empty()) {
    const auto found = engines.find(rec.name);
    if (found != engines.end()) {
      rec.error = "shadowed by " + records[found->second.record].path + " (same engine name)";
    } else {
      rec.loaded = true;
      engines[rec.name] = Loaded{descriptor, records.size(), stamp};
      if (std::find(order.begin(), order.end(), rec.name) == order.end()) order.push_back(rec.name);
    }
  }
  records.push_back(std::move(rec));
}

Registry::Registry() : impl_(std::make_unique<Impl>()) {}
Registry::~Registry() = default;
Registry::Registry(Registry&&) noexcept = default;
Registry& Registry::operator=(Registry&&) noexcept = default;

std::vector<std::string> Registry::default_search_path() {
  std::vector<std::string> dirs = split_path_list(std::getenv("WHIRLBENCH_ENGINE_PATH"));
  const std::string build_dir = WHIRLBENCH_PLUGIN_BUILD_DIR;
  if (!build_dir.empty()) dirs.push_back(build_dir);
  const fs::path relative = WHIRLBENCH_PLUGIN_INSTALL_RELDIR;
  const fs::path exe_dir = executable_directory();
  if (!exe_dir.empty()) dirs.push_back((exe_dir.parent_path() / relative).string());
  const std::string prefix = WHIRLBENCH_INSTALL_PREFIX;
  if (!prefix.empty()) dirs.push_back((fs::path(prefix) / relative).string());
  return dirs;
}

Registry Registry::discover() {
  return discover(default_search_path());
}

Registry Registry::discover(const std::vector<std::string>& directories) {
  Registry r;
  r.impl_->scan(directories);
  return r;
}

const std::vector<PluginRecord>& Registry::plugins() const {
  return impl_->records;
}

std::vector<std::string> Registry::engine_names() const {
  std::vector<std::string> names;
  if (has("reference")) names.emplace_back("reference");
  for (const auto& n : impl_->order) {
    if (n != "reference") names.push_back(n);
  }
  return names;
}

bool Registry::has(const std::string& name) const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->engines.count(name) != 0 || impl_->deferred.count(name) != 0;
}

std::vector<AcceptedPlugin> Registry::accepted() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<AcceptedPlugin> out;
  for (const auto& n : impl_->order) {
    const auto loaded = impl_->engines.find(n);
    if (loaded != impl_->engines.end()) {
      out.push_back({n, impl_->records[loaded->second.record].path, loaded->second.stamp});
    } else if (const auto d = impl_->deferred.find(n); d != impl_->deferred.end()) {
      out.push_back(d->second);
    }
  }
  return out;
}

Registry Registry::from_accepted(const std::vector<AcceptedPlugin>& plugins) {
  Registry r;
  for (const auto& p : plugins) {
    if (p.name.empty() || r.impl_->deferred.count(p.name)) continue;
    r.impl_->deferred[p.name] = p;
    r.impl_->order.push_back(p.name);
  }
  return r;
}

namespace {
std::string loaded_list(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none loaded" : "one of: " + s;
}
}  // namespace

const Registry::Impl::Loaded& Registry::Impl::find(const std::string& name) {
  const std::lock_guard<std::mutex> lock(mutex);
  auto found = engines.find(name);
  if (found != engines.end()) return found->second;
  const auto d = deferred.find(name);
  if (d == deferred.end()) {
    std::vector<std::string> names;
    if (std::find(order.begin(), order.end(), "reference") != order.end())
      names.emplace_back("reference");
    for (const auto& n : order) {
      if (n != "reference") names.push_back(n);
    }
    throw InvalidParameter("engine", name, loaded_list(names));
  }
  const AcceptedPlugin plugin = d->second;
  deferred.erase(d);
  load(plugin.path, plugin.stamp);
  found = engines.find(name);
  if (found == engines.end()) {
    const PluginRecord& rec = records.back();
    throw InvalidParameter(
        "engine", name,
        "a plugin that loads (" + plugin.path + ": " +
            (rec.error.empty() ? "it holds engine '" + rec.name + "'" : rec.error) + ")");
  }
  return found->second;
}

EnginePtr Registry::create(const std::string& name) const {
  const PluginDescriptor* d = impl_->find(name).descriptor;
  Engine* engine = d->create();
  if (engine == nullptr) {
    throw InvalidParameter("engine", name, "a plugin whose create() succeeds (it returned null)");
  }
  return EnginePtr(engine, d->destroy);
}

EngineInfo Registry::info(const std::string& name) const {
  const std::size_t record = impl_->find(name).record;
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->records[record].info;
}

std::vector<std::string> Registry::search_path() const {
  return impl_->directories;
}

}  // namespace whirlbench::engines
