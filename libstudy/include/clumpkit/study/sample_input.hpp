#pragma once
// A sample for `clumpkit compare`: a file of values, or a published summary MEAN:VAR:N.
#include "clumpkit/study/sample_comparison.hpp"

#include <string>

namespace clumpkit::study {

// The numbers of one column of a CSV or plain text file: one value per line, or rows separated
// by commas, semicolons, tabs or spaces; '#' starts a comment; a first row that is not numbers is
// the header. `column` names the column (a header name, or a 1-based number); empty: the only
// column, else the one headed "count". Throws clumpkit::Error naming the file, the line and the fix.
std::vector<double> read_sample_values(const std::string& path, const std::string& column);

// `argument` names a file (read as above), or is MEAN:VAR:N (a summary, variance with n - 1).
Sample read_sample(const std::string& argument, const std::string& column);

}  // namespace clumpkit::study
