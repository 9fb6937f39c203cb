// The one reader of whole text files (model and study files, tables,
// histories): the rule every input file meets before a byte is parsed.
//   - a regular file, or a stream (a pipe, a FIFO, a socket: /dev/stdin);
//     a device (/dev/zero, /dev/urandom, a disk) or a folder is refused;
//   - at most `max_bytes`: a regular file by its size before reading, a
//     stream by stopping one byte past the limit;
//   - with `text_only`, no control characters but tab, CR and LF (a NUL
//     inside a YAML scalar must not cut a number short), named by line.
// Errors are InputError(path, line, field), exit status 2.
#pragma once

#include <cstddef>
#include <string>

namespace roughride {

// Tables and histories (CSV): 1 GiB.
constexpr std::size_t kMaxTableFileBytes = std::size_t(1) << 30;
// Model and study files (YAML): 16 MiB, over 800 times the largest
// built-in model (the tractor-semitrailer, 19.6 KB).
constexpr std::size_t kMaxYamlFileBytes = std::size_t(16) << 20;

struct TextFileRule {
  std::size_t max_bytes = kMaxTableFileBytes;
  bool text_only = false;
  std::string field;  // the option or key that named the file, for messages
  std::string what = "file";  // what the file is, for messages ("model file", "drive history")
};

std::string read_text_file(const std::string& path, const TextFileRule& rule = {});
// The rule's first part alone, for a reader that streams the file itself:
// it exists and is a regular file or a stream, and a regular file is not
// larger than rule.max_bytes. Returns whether it is a regular file.
bool check_input_file(const std::string& path, const TextFileRule& rule = {});

// The text-only part of the rule, for a text that did not come through
// read_text_file (a model given in memory): InputError(path, line, field)
// at the first control character but tab, CR and LF.
void check_text_only(const std::string& text, const std::string& path, const std::string& what,
                     const std::string& field = "");

// Why `path` is not a regular file, as a phrase for a message ("no such
// file", "a FIFO, not a regular file", "a device, not a regular file", "a
// folder, not a file", "cannot be looked up: File name too long"); empty
// when it is one. Never throws.
std::string not_a_regular_file(const std::string& path);

}  // namespace roughride
