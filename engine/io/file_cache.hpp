// What a block reads from a data file, kept while the file is unchanged: compiling a diagram again
// (a sweep compiles it once per case, docs/diagram-format.md#7-sweeps-many-runs-of-one-diagram) finds the samples already read and checked instead
// of parsing the CSV or MAT-file again. Thread-safe: the cases of a sweep compile side by side.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <typeinfo>

namespace blockrun {

namespace detail {
// The entry for `key` if `file` still has the size and modification time it had when the entry
// was made, else null (an absent or edited file); `make` builds a missing entry outside the lock.
std::shared_ptr<const void> cached_file_entry(const std::string& file, const std::string& key,
                                              const std::function<std::shared_ptr<const void>()>& make);
}  // namespace detail

// `read()`'s result for `file`, read at most once while the file keeps its size and modification
// time. `variant` tells apart different readings of the same file (columns, variable). A refusal
// thrown by `read` is not kept: the next compile reads the file again and refuses it again.
template <class T>
std::shared_ptr<const T> read_cached(const std::string& file, const std::string& variant, const std::function<T()>& read) {
  const std::string key = std::string(typeid(T).name()) + '\n' + variant;
  return std::static_pointer_cast<const T>(
      detail::cached_file_entry(file, key, [&] { return std::static_pointer_cast<const void>(std::make_shared<const T>(read())); }));
}

}  // namespace blockrun
