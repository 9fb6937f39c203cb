#include "roughride/road/delimited.hpp"

#include <algorithm>

#include "roughride/io/text.hpp"

namespace roughride::detail {

DelimitedLayout delimited_layout(std::string_view line, const std::string& path, int line_number,
                                 const ProfileReadOptions& options) {
  DelimitedLayout layout;
  layout.delimiter = text::detect_delimiter(line, ",;");
  std::vector<std::string_view> fields;
  split_fields(line, layout.delimiter, fields);
  double probe = 0;
  layout.header = !parse_double(fields[0], probe);
  const std::size_t ncol = layout.columns = fields.size();
  if (ncol < 2 || ncol > 3)
    throw InputError(path, line_number, "",
                     fmt::format("expected 2 or 3 columns (x and one or two tracks), found {}", ncol));
  std::string header_unit;
  if (layout.header) {
    for (auto f : fields) {
      const std::string name(trim(f));
      if (std::find(layout.names.begin(), layout.names.end(), name) != layout.names.end())
        throw InputError(path, line_number, name,
                         fmt::format("the header names column {} twice", excerpt(name)));
      layout.names.push_back(name);
    }
    std::vector<std::string> base;
    for (std::size_t c = 1; c < ncol; ++c) {
      auto [name, unit] = split_unit(layout.names[c]);
      base.push_back(name);
      if (unit.empty()) continue;
      if (length_unit_scale(unit) == 0)
        throw InputError(path, line_number, layout.names[c], fmt::format("unknown unit '{}'", unit));
      if (!header_unit.empty() && header_unit != to_lower(unit))
        throw InputError(path, line_number, layout.names[c], "columns in different units");
      header_unit = to_lower(unit);
    }
    if (ncol == 2) {
      layout.track_names = {base[0].empty() ? std::string("z") : base[0]};
    } else {
      layout.track_names = {"left", "right"};
      if (to_lower(base[0]) == "right" && to_lower(base[1]) == "left") layout.swap_left_right = 1;
    }
  } else {
    layout.names = ncol == 2 ? std::vector<std::string>{"x", "z"} : std::vector<std::string>{"x", "left", "right"};
    layout.track_names = ncol == 2 ? std::vector<std::string>{"z"} : std::vector<std::string>{"left", "right"};
  }
  const std::string unit =
      !options.units.empty() ? to_lower(options.units) : (header_unit.empty() ? "m" : header_unit);
  layout.scale = length_unit_scale(unit);
  if (layout.scale == 0) throw InputError(path, 0, "units", fmt::format("unknown unit '{}' (m, mm, cm, in, ft)", unit));
  return layout;
}

}  // namespace roughride::detail
