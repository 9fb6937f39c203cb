#include "roughride/error.hpp"

namespace roughride {

std::string printable(std::string_view text) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    // A whole UTF-8 sequence is kept (names in other scripts stay readable).
    int extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xE ? 2 : (c >> 3) == 0x1E ? 3 : -1;
    bool ok = extra >= 0 && i + std::size_t(extra) < text.size();
    for (int k = 1; ok && k <= extra; ++k) ok = (static_cast<unsigned char>(text[i + std::size_t(k)]) >> 6) == 0x2;
    if (ok && extra == 0 && (c >= 0x20 || c == '\n') && c != 0x7f) {
      out += char(c);
      ++i;
    } else if (ok && extra > 0) {
      out.append(text.substr(i, std::size_t(extra) + 1));
      i += std::size_t(extra) + 1;
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 0xF];
      ++i;
    }
  }
  return out;
}

namespace {
// Cuts UTF-8 text after `max_chars` characters (code points).
std::string cut(const std::string& text, std::size_t max_chars) {
  std::size_t chars = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if ((static_cast<unsigned char>(text[i]) >> 6) == 0x2) continue;  // a continuation byte
    if (chars++ == max_chars) return text.substr(0, i) + "…";
  }
  return text;
}
}  // namespace

std::string excerpt(std::string_view text, std::size_t max_chars) {
  std::string one_line(text);
  for (char& c : one_line)
    if (c == '\n') c = ' ';
  std::string out(1, '\'');
  out.append(cut(printable(one_line), max_chars));
  out.push_back('\'');
  return out;
}

namespace {
std::string format_location(const std::string& file, int line, const std::string& field,
                            const std::string& message) {
  std::string out;
  if (!file.empty()) {
    out += file;
    if (line > 0) out += ":" + std::to_string(line);
    out += ": ";
  } else if (line > 0) {
    out += "line " + std::to_string(line) + ": ";
  }
  if (!field.empty()) out.append("field '").append(field).append("': ");
  out.append(message);
  return out;
}
}  // namespace

InputError::InputError(std::string file, int line, std::string field, const std::string& message)
    : std::runtime_error(format_location(file, line, cut(printable(field), 64), printable(message))),
      file_(std::move(file)),
      line_(line),
      field_(cut(printable(field), 64)),
      detail_(printable(message)) {}

}  // namespace roughride
