// Scores trackers on a dataset: overall, per sequence and per attribute, as a table and as JSON.
#pragma once

#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "eval/dataset.h"
#include "eval/long_term.h"
#include "eval/metrics.h"
#include "eval/reset_metrics.h"
#include "eval/results.h"

namespace rgbt::eval {

struct TrackerReport {
  std::string name;
  std::size_t sequences = 0;
  std::optional<Score> overall;                             // from no-reset results
  std::vector<std::pair<std::string, Score>> per_sequence;  // in the dataset's order
  struct AttributeScore {
    Score score;
    std::size_t sequences = 0;
  };
  std::map<std::string, AttributeScore> attributes;
  std::optional<ResetScore> reset;  // from trajectories
  // From no-reset results with confidences, on the sequences that have them.
  struct LongTerm {
    LongTermScore score;
    std::size_t sequences = 0;
    // Each sequence's returns of the target, at the threshold of the best F.
    std::vector<std::pair<std::string, std::vector<Reacquisition>>> returns;
  };
  std::optional<LongTerm> long_term;
  std::vector<TrackerResults::Skipped> skipped;
};

TrackerReport score_tracker(const Dataset& dataset, const TrackerResults& results);

// Best first: by the protocol's success score, then precision; trackers with only
// trajectories by EAO.
void rank(std::vector<TrackerReport>& reports);

void print_table(std::ostream& out, Protocol protocol, const std::vector<TrackerReport>& reports);

// The protocol's metric keys and values, e.g. "mpr":0.8067,"msr":0.5695 (no braces).
std::string score_members_json(Protocol protocol, const Score& score);

// {"protocol":…,"trackers":[{"name","sequences","frames", metric keys, "per_sequence",
// "attributes", with trajectories "accuracy","robustness","eao", and with confidences
// "long_term":{"precision","recall","f_score","threshold","precision_curve","recall_curve",
// "returns":{SEQ:[{"frame","delay"}]}}}]} (frames 1-based, a delay never reached null)
std::string to_json(Protocol protocol, const std::vector<TrackerReport>& reports);

}  // namespace rgbt::eval
