#include "roughride/io/read_file.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "roughride/error.hpp"

namespace roughride {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

std::string size_text(std::size_t bytes) {
  return bytes >= (std::size_t(1) << 20) ? fmt::format("{:g} MiB", double(bytes) / double(1 << 20))
                                         : fmt::format("{} bytes", bytes);
}

// The rule's checks on the file's status, which is returned.
struct stat checked_status(const std::string& path, const TextFileRule& rule) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(path, 0, rule.field, fmt::format("cannot open the {}: {}", rule.what, std::strerror(errno)));
  const bool regular = S_ISREG(st.st_mode);
  const bool stream = S_ISFIFO(st.st_mode) || S_ISSOCK(st.st_mode);
  if (S_ISDIR(st.st_mode)) throw InputError(path, 0, rule.field, fmt::format("the {} is a folder", rule.what));
  if (!regular && !stream)
    throw InputError(path, 0, rule.field,
                     fmt::format("the {} is a device, not a file or a stream: nothing is read from it", rule.what));
  if (regular && std::size_t(st.st_size) > rule.max_bytes)
    throw InputError(path, 0, rule.field,
                     fmt::format("the {} has {}, more than the {} a {} may have", rule.what,
                                 size_text(std::size_t(st.st_size)), size_text(rule.max_bytes), rule.what));
  return st;
}

}  // namespace

std::string not_a_regular_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return errno == ENOENT ? std::string("no such file")
                           : fmt::format("cannot be looked up: {}", std::strerror(errno));
  if (S_ISREG(st.st_mode)) return "";
  if (S_ISDIR(st.st_mode)) return "a folder, not a file";
  if (S_ISFIFO(st.st_mode)) return "a FIFO, not a regular file (it is read more than once: save the stream first)";
  if (S_ISSOCK(st.st_mode)) return "a socket, not a regular file";
  return "a device, not a regular file: nothing is read from it";
}

bool check_input_file(const std::string& path, const TextFileRule& rule) {
  return S_ISREG(checked_status(path, rule).st_mode);
}

std::string read_text_file(const std::string& path, const TextFileRule& rule) {
  const struct stat st = checked_status(path, rule);
  const bool regular = S_ISREG(st.st_mode);
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) throw InputError(path, 0, rule.field, fmt::format("cannot open the {}: {}", rule.what, std::strerror(errno)));
  std::string text;
  if (regular) text.reserve(std::size_t(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(buffer, 1, sizeof buffer, f.get());
    if (n == 0) break;
    if (text.size() + n > rule.max_bytes)
      throw InputError(path, 0, rule.field,
                       fmt::format("the {} goes on past {}, the most a {} may have", rule.what,
                                   size_text(rule.max_bytes), rule.what));
    text.append(buffer, n);
  }
  if (std::ferror(f.get()))
    throw InputError(path, 0, rule.field, fmt::format("cannot read the {}: {}", rule.what, std::strerror(errno)));
  if (rule.text_only) check_text_only(text, path, rule.what, rule.field);
  return text;
}

void check_text_only(const std::string& text, const std::string& path, const std::string& what,
                     const std::string& field) {
  int line = 1;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') ++line;
    else if (u < 0x20 && c != '\t' && c != '\r')
      throw InputError(path, line, field,
                       fmt::format("control character 0x{:02x} in the {}: not a text file, or damaged", u, what));
    else if (u == 0x7f)
      throw InputError(path, line, field, fmt::format("control character 0x7f in the {}", what));
  }
}

}  // namespace roughride
