#pragma once
// Terminal pieces shared by `clumpkit pile`, `repose`, `study` and `calibrate`: the progress
// line of a pile, the read-out in lines, the range check of --scale, the measured values.
#include "clumpkit/dem/piling/pile.hpp"
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/study/statistics.hpp"

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace clumpkit::cli {

class ProgressLine;

// A pile's progress in one line (`label` first when given: phase, simulated time of the
// planned, rms speed, ETA), shown on `line` (a live line on a terminal, a line every 30 s in a log).
std::string pile_progress_text(const dem::PilingProgress& p, const std::string& label = "");
std::function<void(const dem::PilingProgress&)> pile_progress(ProgressLine& line, const std::string& label = "");
// The same for the piles of a campaign (a study, a calibration), each with its job's label.
std::function<void(const std::string&, const dem::PilingProgress&)> campaign_pile_progress(ProgressLine& line);

// The read-out in lines: each angle with its standard error and sides, the bins, the
// sensitivity range.
std::string repose_summary(const dem::ReposeResult& r);

// --scale S given: finite and in [0.001, 100], else an error naming the option; sets c.scale.
void apply_scale_option(dem::PilingConfig& c, const std::optional<double>& scale);

// A measured value MEAN[:SD[:N]] given to `option` (study::parse_measured), with a warning when
// an SD comes without its N (3 laboratory repeats are then assumed).
study::Measured measured_option(const std::string& text, const std::string& option, double lo = 0, double hi = 90,
                                const std::string& unit = "degrees");

// --engine and --collect DIR of `study` and `calibrate`: --collect hands the piles to another
// machine as LIGGGHTS decks in DIR (then the output directory); --engine native beside it is an
// error; no --engine and no --collect is native.
struct PileEngineChoice {
  dem::PilingEngine engine = dem::PilingEngine::native;
  bool hand_off = false;
  std::string dir;
};
PileEngineChoice pile_engine_choice(const std::string& engine, const std::string& collect, const std::string& dir);

// The decks not yet run (hand-off): writes DIR/run-decks.sh and prints how to run them and that
// running `command` again collects them; `stage` names what they are ("the design").
void print_pending_decks(const std::filesystem::path& dir, const std::vector<std::filesystem::path>& pending, int processes,
                         const std::string& stage, const std::string& command);

}  // namespace clumpkit::cli
