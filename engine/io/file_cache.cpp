#include "engine/io/file_cache.hpp"

#include <filesystem>
#include <map>
#include <mutex>
#include <system_error>

namespace blockrun::detail {

namespace {
struct Entry {
  std::uintmax_t size = 0;
  std::filesystem::file_time_type stamp;
  std::shared_ptr<const void> value;
};
struct Cache {
  std::mutex mutex;
  std::map<std::string, Entry> entries;  // file + '\n' + key
};
Cache& cache() {
  static Cache c;
  return c;
}
}  // namespace

std::shared_ptr<const void> cached_file_entry(const std::string& file, const std::string& key,
                                              const std::function<std::shared_ptr<const void>()>& make) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  const auto stamp = ec ? std::filesystem::file_time_type{} : std::filesystem::last_write_time(file, ec);
  if (ec) return make();  // no such file: `make` refuses it
  const std::string id = file + '\n' + key;
  Cache& c = cache();
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    if (auto it = c.entries.find(id); it != c.entries.end() && it->second.size == size && it->second.stamp == stamp)
      return it->second.value;
  }
  std::shared_ptr<const void> value = make();
  std::lock_guard<std::mutex> lock(c.mutex);
  if (c.entries.size() > 64) c.entries.clear();  // a long-lived process reading many files: stay small
  c.entries[id] = Entry{size, stamp, value};
  return value;
}

}  // namespace blockrun::detail
