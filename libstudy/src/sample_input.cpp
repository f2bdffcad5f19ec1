#include "clumpkit/study/sample_input.hpp"

#include "clumpkit/error.hpp"
#include "clumpkit/input_file.hpp"
#include "clumpkit/study/statistics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

namespace clumpkit::study {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::vector<std::string> fields(const std::string& line) {
  const bool delimited = line.find_first_of(",;\t") != std::string::npos;
  std::vector<std::string> out;
  if (delimited) {
    std::string item;
    for (char ch : line) {
      if (ch == ',' || ch == ';' || ch == '\t') out.push_back(trim(item)), item.clear();
      else item += ch;
    }
    out.push_back(trim(item));
  } else {
    std::istringstream ss(line);
    for (std::string item; ss >> item;) out.push_back(item);
  }
  return out;
}

}  // namespace

std::vector<double> read_sample_values(const std::string& path, const std::string& column) {
  const std::string text = read_input_file(path, 64u << 20, "sample file");
  std::istringstream in(text);
  std::vector<std::string> header;
  std::vector<double> values;
  int col = -1, line_no = 0, width = -1;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (trim(line).empty()) continue;
    const auto row = fields(line);
    const bool numbers = std::all_of(row.begin(), row.end(), [](const std::string& f) { return finite_number(f).has_value(); });
    if (width < 0) {  // the first row: a header, or the first values
      width = static_cast<int>(row.size());
      if (!numbers) header = row;
      if (!column.empty()) {
        if (const auto k = finite_number(column); k && *k >= 1 && *k == static_cast<int>(*k)) col = static_cast<int>(*k) - 1;
        else if (auto it = std::find(header.begin(), header.end(), column); it != header.end()) col = static_cast<int>(it - header.begin());
        else
          throw Error(fmt::format("{}: no column '{}'{}; give --column a header name or a column number (1 to {})", path, column,
                                  header.empty() ? " (the file has no header row)" : fmt::format(" (its columns: {})", fmt::join(header, ", ")),
                                  width));
      } else if (width == 1) col = 0;
      else if (auto it = std::find(header.begin(), header.end(), "count"); it != header.end()) col = static_cast<int>(it - header.begin());
      else
        throw Error(fmt::format("{}: {} columns{}; say which holds the sample with --column NAME or --column K", path, width,
                                header.empty() ? "" : fmt::format(" ({})", fmt::join(header, ", "))));
      if (col >= width) throw Error(fmt::format("{}: column {} does not exist: the file has {} column(s)", path, col + 1, width));
      if (!numbers) continue;
    }
    if (static_cast<int>(row.size()) <= col)
      throw Error(fmt::format("{}, line {}: {} field(s), the sample's column is number {}; fix the row or remove it", path, line_no, row.size(), col + 1));
    const auto x = finite_number(row[col]);
    if (!x) throw Error(fmt::format("{}, line {}: '{}' is not a finite number", path, line_no, row[col]));
    values.push_back(*x);
    if (values.size() > 10'000'000) throw Error(fmt::format("{}: more than 10 million values; compare a subsample", path));
  }
  if (values.size() < 2) throw Error(fmt::format("{}: {} value(s) found; a sample needs at least 2", path, values.size()));
  return values;
}

Sample read_sample(const std::string& argument, const std::string& column) {
  std::error_code ec;
  if (std::filesystem::exists(argument, ec)) return sample_of(argument, read_sample_values(argument, column));
  std::vector<std::string> parts;
  std::stringstream ss(argument);
  for (std::string item; std::getline(ss, item, ':');) parts.push_back(item);
  if (parts.size() == 3) {
    const auto mean = finite_number(parts[0]), var = finite_number(parts[1]), n = finite_number(parts[2]);
    if (mean && var && n) {
      if (*n < 2 || *n != std::floor(*n))
        throw Error(fmt::format("'{}': the sample size {} must be a whole number of at least 2", argument, parts[2]));
      if (*n > 1e9)
        throw Error(fmt::format("'{}': the sample size {} is more than the 1e9 a summary takes; no pile campaign or "
                                "laboratory series is that long (check the N of MEAN:VAR:N)",
                                argument, parts[2]));
      return sample_summary(argument, *mean, *var, static_cast<int>(*n));
    }
  }
  throw Error(fmt::format("'{}' is neither a file nor a summary MEAN:VAR:N (e.g. 3.831:0.5486:20, the variance with n - 1)", argument));
}

}  // namespace clumpkit::study
