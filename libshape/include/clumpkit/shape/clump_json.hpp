#pragma once
// The clump file's JSON (clump_file.hpp writes and reads it), for commands that print it.
#include "clumpkit/shape/clump_file.hpp"

#include <nlohmann/json.hpp>

namespace clumpkit::shape {

nlohmann::json to_json(const ClumpDocument& doc);
nlohmann::json to_json(const ClumpMetrics& m);

}  // namespace clumpkit::shape
