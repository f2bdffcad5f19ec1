#include "clumpkit/study/until_decided.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/study/job_pool.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <mutex>

namespace clumpkit::study {
namespace {

struct Chosen {
  int spheres = 0, pile = 0;  // pile from 1, as the directories name it
  std::string line;           // "N = 15 pile 4: for N = 15, internal against the measured 41.1° (7 comparison(s) open)"
};

// What the journal belongs to: the counts, the first piles, the measured angles, the rule and
// every count's first pile (its fingerprint: clump, config, engine).
std::string study_key(const StudySpec& spec, const std::vector<StudyRow>& rows, const SequentialRule& rule) {
  std::string key = fmt::format("repeats {} alpha {} tolerance {} max_piles {} internal {} {} {} external {} {} {}", spec.repeats, rule.alpha,
                                rule.tolerance, rule.max_piles, spec.internal.mean, spec.internal.sd, spec.internal.n, spec.external.mean,
                                spec.external.sd, spec.external.n);
  for (const auto& row : rows) {
    const PileJob job = study_pile_job(spec, row, 0, 1);
    key += fmt::format("; N {} {}", row.spheres, dem::pile_fingerprint(job.config, *job.clump, spec.engine));
  }
  return key;
}

std::filesystem::path journal_path(const StudySpec& spec) { return spec.dir / "until-decided.json"; }

void write_journal(const StudySpec& spec, const std::string& key, const std::vector<Chosen>& chosen) {
  nlohmann::json j{{"study", key}, {"piles", nlohmann::json::array()}};
  for (const auto& c : chosen) j["piles"].push_back({{"spheres", c.spheres}, {"pile", c.pile}, {"for", c.line}});
  write_file_atomically(journal_path(spec), j.dump(2) + "\n");
}

// The journal's piles when it is this study's; else none, and `note` says why.
std::vector<Chosen> read_journal(const StudySpec& spec, const std::string& key, std::string& note) {
  std::vector<Chosen> out;
  std::ifstream in(journal_path(spec));
  if (!in) return out;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("study").get<std::string>() != key) {
      note = fmt::format("{} is another study's (other counts, angles, rule or piles): its piles are chosen afresh", journal_path(spec).string());
      return out;
    }
    for (const auto& p : j.at("piles")) out.push_back({p.at("spheres").get<int>(), p.at("pile").get<int>(), p.at("for").get<std::string>()});
  } catch (const std::exception& e) {
    note = fmt::format("{} cannot be read ({}): its piles are chosen afresh", journal_path(spec).string(), e.what());
    out.clear();
  }
  return out;
}

std::vector<CountPiles> ended_piles(const std::vector<StudyRow>& rows, const std::vector<std::vector<char>>& ended) {
  std::vector<CountPiles> counts;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    CountPiles c{rows[r].spheres, {}, {}};
    for (std::size_t k = 0; k < rows[r].piles.size(); ++k)
      if (ended[r][k]) c.internal.push_back(rows[r].piles[k].internal.mean_deg()), c.external.push_back(rows[r].piles[k].external.mean_deg());
    counts.push_back(std::move(c));
  }
  return counts;
}

int open_comparisons(const SequentialState& s) {
  int open = 0;
  for (const auto& c : s.comparisons) open += c.decided == Decided::open;
  return open;
}

// The piles after the first, as a stream: what is chosen (journalled) and what has ended. `next`
// runs one thread at a time (run_job_stream); a pile's end comes from its own thread, so every
// member is read and written under `io`.
struct PileStream {
  StudySpec& spec;
  std::vector<StudyRow>& rows;
  const UntilDecided& until;
  std::function<void(const std::string&)> say;
  std::vector<std::filesystem::path>& pending;
  std::string key;
  std::vector<Chosen> chosen;  // the journal: replayed first, then appended
  std::size_t replayed = 0;
  std::vector<std::vector<char>> ended;  // per count, per pile
  bool budget_spent = false;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  PileJobOptions options;
  std::mutex io;

  PileStream(StudySpec& s, std::vector<StudyRow>& r, const UntilDecided& u, std::function<void(const std::string&)> line,
             std::vector<std::filesystem::path>& p)
      : spec(s), rows(r), until(u), say(std::move(line)), pending(p), options(pile_options(s)) {
    spec.piles_per_count.clear();
    for (const auto& row : rows) spec.piles_per_count.push_back(static_cast<int>(row.piles.size())), ended.emplace_back(row.piles.size(), 1);
    key = study_key(spec, rows, until.rule);
    std::string note;
    chosen = read_journal(spec, key, note);
    if (!note.empty()) say(note);
  }

  int row_of(int spheres) const {
    for (std::size_t r = 0; r < rows.size(); ++r)
      if (rows[r].spheres == spheres) return static_cast<int>(r);
    return -1;
  }

  // The journal's next pile (its row; `line` its reason), or -1 when the journal is done or stops
  // following the piles here (its rest is dropped, said).
  int journal_choice(std::string& line) {
    if (replayed == chosen.size()) return -1;
    const Chosen& c = chosen[replayed];
    const int r = row_of(c.spheres);
    if (r < 0 || c.pile != spec.piles_per_count[static_cast<std::size_t>(r)] + 1 || c.pile > until.rule.max_piles) {
      say(fmt::format("{}: its pile {} of N = {} does not follow the piles here; the rest of it is chosen afresh", journal_path(spec).string(),
                      c.pile, c.spheres));
      chosen.resize(replayed);
      write_journal(spec, key, chosen);
      return -1;
    }
    line = c.line;
    ++replayed;
    say(fmt::format("until decided: {} (journalled)", line));
    return r;
  }

  // The rule's next pile from the piles that have ended (journalled), or -1: nothing to start now.
  int rule_choice(std::string& line) {
    const SequentialState state = sequential_state(ended_piles(rows, ended), spec.internal, spec.external, until.rule);
    if (state.decided) return -1;  // a running pile may still open it again
    if (until.budget_hours && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 3600 >= *until.budget_hours) {
      budget_spent = true;
      return -1;
    }
    std::vector<int> running;
    for (const auto& e : ended) running.push_back(static_cast<int>(std::count(e.begin(), e.end(), 0)));
    const std::optional<NextPile> pick = next_pile(state, spec.piles_per_count, running, until.rule);
    if (!pick) return -1;
    const auto r = static_cast<std::size_t>(pick->row);
    line = fmt::format("N = {} pile {}: for {} ({} comparison(s) open)", rows[r].spheres, spec.piles_per_count[r] + 1, pick->for_what,
                       open_comparisons(state));
    chosen.push_back({rows[r].spheres, spec.piles_per_count[r] + 1, line});
    write_journal(spec, key, chosen);
    replayed = chosen.size();
    say(fmt::format("until decided: {}", line));
    return pick->row;
  }

  // The job of the next pile, or none.
  std::function<void()> next() {
    const std::lock_guard lock(io);
    if (!pending.empty()) return {};
    std::string line;
    int r = journal_choice(line);
    if (r < 0) r = rule_choice(line);
    if (r < 0) return {};
    const auto row = static_cast<std::size_t>(r);
    const int k = spec.piles_per_count[row]++;
    rows[row].piles.emplace_back();
    ended[row].push_back(0);
    spec.sequence.push_back(line);
    return [this, row, k, job = study_pile_job(spec, rows[row], k, k + 1)] {
      std::string how;
      dem::ReposeResult result = run_pile_job(job, options, how);
      const std::lock_guard done(io);
      say(pile_line(job.label, result, how));
      if (result.pending) pending.push_back(job.dir / "liggghts");
      rows[row].piles[static_cast<std::size_t>(k)] = std::move(result);
      ended[row][static_cast<std::size_t>(k)] = 1;
    };
  }

  // How it ended, the sequence's last line.
  void finish() {
    const SequentialState state = sequential_state(ended_piles(rows, ended), spec.internal, spec.external, until.rule);
    int piles = 0;
    for (int k : spec.piles_per_count) piles += k;
    if (state.decided) {
      spec.sequence.push_back(fmt::format("every comparison decided after {} piles", piles));
      say("until decided: every comparison is decided");
      return;
    }
    const int open = open_comparisons(state);
    const std::string stop = budget_spent ? fmt::format("the budget of {:g} h is spent", *until.budget_hours)
                                          : fmt::format("the counts of the {} open comparisons have --max-piles {} piles", open,
                                                        until.rule.max_piles);
    spec.sequence.push_back(fmt::format("stopped with {} comparison(s) open: {}", open, stop));
    say(fmt::format("until decided: stopped with {} comparison(s) open: {}", open, stop));
  }
};

}  // namespace

void add_piles_until_decided(StudySpec& spec, std::vector<StudyRow>& rows, const UntilDecided& until,
                             const std::function<void(const StudyProgress&)>& progress, std::vector<std::filesystem::path>& pending) {
  if (!pending.empty()) return;  // --collect: the first piles' decks run elsewhere first
  PileStream stream(spec, rows, until, [&](const std::string& m) {
    if (progress) progress({m});
  }, pending);
  run_job_stream(spec.jobs, [&] { return stream.next(); });
  if (pending.empty()) stream.finish();
}

}  // namespace clumpkit::study
