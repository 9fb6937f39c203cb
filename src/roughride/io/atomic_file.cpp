#include "roughride/io/atomic_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "roughride/error.hpp"

namespace roughride {

AtomicOutputFile::AtomicOutputFile(std::string path) : path_(std::move(path)) {
  temp_path_ = path_ + ".tmp" + std::to_string(::getpid());
  out_.open(temp_path_, std::ios::out | std::ios::trunc);
  if (!out_) throw InputError(path_, 0, "", "cannot open output file for writing");
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temp_path_, ec);
  }
}

void AtomicOutputFile::commit() {
  out_.flush();
  const bool ok = bool(out_);
  out_.close();
  if (!ok) throw std::runtime_error("write failed: " + path_);
  std::error_code ec;
  std::filesystem::rename(temp_path_, path_, ec);
  if (ec) throw std::runtime_error("cannot rename " + temp_path_ + " to " + path_ + ": " + ec.message());
  committed_ = true;
}

}  // namespace roughride
