// Output files that appear whole or not at all: data is written to a
// temporary name beside the target and renamed on commit(). If the object is
// destroyed without commit() (an error was thrown), the temporary is removed,
// so a failed run never leaves a partial file behind.
#pragma once

#include <fstream>
#include <string>

namespace roughride {

class AtomicOutputFile {
 public:
  explicit AtomicOutputFile(std::string path);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  // Flushes, closes and renames onto the target path. Throws on I/O failure.
  void commit();

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace roughride
