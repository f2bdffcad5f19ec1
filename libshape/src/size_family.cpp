#include "clumpkit/shape/size_family.hpp"

#include "clumpkit/error.hpp"
#include "clumpkit/value_text.hpp"

#include <boost/math/distributions/normal.hpp>
#include <fmt/format.h>

#include <cmath>

namespace clumpkit::shape {

std::vector<SizeClass> normal_size_classes(double mean, double sd, int bins) {
  if (!(mean > 0) || !std::isfinite(mean) || !(sd >= 0) || !std::isfinite(sd) || bins < 1 || bins > max_size_classes)
    throw Error(fmt::format("a normal size family needs MEAN > 0, SD >= 0 and 1 to {} BINS (got {:g}, {:g}, {})", max_size_classes,
                            mean, sd, bins));
  const boost::math::normal_distribution<double> unit(0, 1);
  std::vector<SizeClass> out;
  for (int k = 0; k < bins; ++k) {
    const double s = mean + sd * boost::math::quantile(unit, (k + 0.5) / bins);  // median of bin k
    if (!(s > 0)) throw Error(fmt::format("the normal size family N({:g}, {:g}) reaches non-positive sizes; lower SD", mean, sd));
    out.push_back({s, 1.0 / bins});
  }
  return out;
}

std::vector<SizeClass> parse_size_family(const std::string& spec, const std::string& what) {
  const auto parse_list = [&](const std::string& s) {
    std::vector<double> v;
    std::size_t start = 0;
    while (start <= s.size()) {
      const auto end = s.find(',', start);
      const std::string item = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
      const NumberText n = read_number(item);
      if (!n.why.empty() || !std::isfinite(n.value)) throw Error(fmt::format("{}: '{}' is not a finite number", what, item));
      v.push_back(n.value);
      if (end == std::string::npos) break;
      start = end + 1;
    }
    return v;
  };
  if (spec.rfind("normal:", 0) == 0) {
    const auto v = parse_list(spec.substr(7));
    if (v.size() != 3 || v[2] != std::floor(v[2]) || v[2] < 1 || v[2] > max_size_classes)
      throw Error(fmt::format("{} normal:MEAN,SD,BINS needs MEAN > 0, SD >= 0 and a whole BINS from 1 to {}", what, max_size_classes));
    try {
      return normal_size_classes(v[0], v[1], static_cast<int>(v[2]));
    } catch (const Error& e) {
      throw Error(fmt::format("{}: {}", what, e.what()));
    }
  }
  const auto v = parse_list(spec);
  if (v.size() > static_cast<std::size_t>(max_size_classes)) throw Error(fmt::format("{}: more than {} sizes", what, max_size_classes));
  std::vector<SizeClass> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!(v[i] > 0)) throw Error(fmt::format("{}: scale {} must be positive", what, v[i]));
    for (std::size_t j = 0; j < i; ++j)  // two classes of one size would be written as one template twice
      if (v[j] == v[i]) throw Error(fmt::format("{}: scale {:g} is given twice; name each size class once", what, v[i]));
    out.push_back({v[i], 1.0 / v.size()});
  }
  return out;
}

}  // namespace clumpkit::shape
