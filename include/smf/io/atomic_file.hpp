#pragma once
// Files that appear whole or not at all, the one way every layer writes one: the bytes go to a
// temporary sibling "<path>.tmp.<pid>" (two processes never share one), and commit() flushes them
// to disk (fsync) and renames the temporary over `path`. An AtomicFile destroyed uncommitted (an
// exception, an unfinished stream) removes its temporary; a killed process leaves at most a stray
// temporary, never a half-written file under the final name.
//   AtomicFile f(path); f.stream() << ...; f.commit();      streamed writers (frame sinks)
//   write_file_atomic(path, [&](std::ostream& out) {...});  everything else
// Errors are std::runtime_error naming `path` and what failed.
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

namespace smf {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp." + std::to_string(::getpid())) {
    out_.open(tmp_, std::ios::binary | std::ios::trunc);
    if (!out_) throw std::runtime_error(path_ + ": cannot open the temporary file '" + tmp_ + "' for writing");
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile() {
    if (committed_) return;
    out_.close();
    std::remove(tmp_.c_str());
  }

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  bool committed() const { return committed_; }

  // Flushes, syncs and renames into place; on any failure the temporary is removed and it throws.
  void commit() {
    if (committed_) throw std::logic_error(path_ + ": AtomicFile committed twice");
    out_.flush();
    const bool written = bool(out_);
    out_.close();
    if (!written || out_.fail()) fail("writing failed (disk full or no permission?)");
    const int fd = ::open(tmp_.c_str(), O_RDONLY);  // fsync through a descriptor of the closed file
    const bool synced = fd >= 0 && ::fsync(fd) == 0;
    if (fd >= 0) ::close(fd);
    if (!synced) fail("cannot flush it to disk");
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) fail("cannot rename '" + tmp_ + "' into place");
    committed_ = true;
  }

 private:
  [[noreturn]] void fail(const std::string& what) {
    std::remove(tmp_.c_str());
    committed_ = true;  // nothing left for the destructor
    throw std::runtime_error(path_ + ": " + what);
  }
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

// path    destination file
// writer  fills the stream (binary mode); an exception from it removes the temporary and rethrows
inline void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  AtomicFile f(path);
  writer(f.stream());
  f.commit();
}

}  // namespace smf
