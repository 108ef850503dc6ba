#pragma once
// Write a file through a temporary sibling and rename it into place, so a crash or an exception
// never leaves a half-written file under the final name.
#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

namespace smf {

// path    destination file
// writer  fills the stream (binary mode); an exception from it removes the temporary and rethrows
inline void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot open '" + tmp + "' for writing");
    try {
      writer(out);
      out.flush();
      if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename '" + tmp + "' into place");
  }
}

}  // namespace smf
