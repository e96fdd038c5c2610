// Turns result folders into scores and writes them as a ranked table and as JSON.
#include "eval/report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "base/json.h"

namespace rgbt::eval {
namespace {

struct MetricKey {
  const char* name;
  double Score::*field;
};

std::vector<MetricKey> metric_keys(Protocol protocol) {
  switch (protocol) {
    case Protocol::rgbt234:
      return {{"mpr", &Score::pr}, {"msr", &Score::sr}};
    case Protocol::gtot:
      return {{"pr", &Score::pr}, {"sr", &Score::sr}};
    case Protocol::lasher:
      return {{"pr", &Score::pr}, {"npr", &Score::npr}, {"sr", &Score::sr}};
  }
  return {};
}

std::string json_curve(const std::vector<double>& curve) {
  std::string out = "[";
  for (std::size_t i = 0; i < curve.size(); ++i)
    out += (i ? "," : "") + base::json_number(curve[i]);
  return out + "]";
}

std::string long_term_json(const TrackerReport::LongTerm& lt) {
  std::ostringstream out;
  out << ",\"long_term\":{\"sequences\":" << lt.sequences
      << ",\"precision\":" << base::json_number(lt.score.precision_at)
      << ",\"recall\":" << base::json_number(lt.score.recall_at)
      << ",\"f_score\":" << base::json_number(lt.score.f_score)
      << ",\"threshold\":" << base::json_number(lt.score.threshold)
      << ",\"precision_curve\":" << json_curve(lt.score.precision)
      << ",\"recall_curve\":" << json_curve(lt.score.recall) << ",\"returns\":{";
  for (std::size_t i = 0; i < lt.returns.size(); ++i) {
    out << (i ? "," : "") << base::json_string(lt.returns[i].first) << ":[";
    const std::vector<Reacquisition>& returns = lt.returns[i].second;
    for (std::size_t k = 0; k < returns.size(); ++k) {
      out << (k ? "," : "") << "{\"frame\":" << returns[k].returned + 1
          << ",\"delay\":" << (returns[k].delay ? std::to_string(*returns[k].delay) : "null")
          << "}";
    }
    out << "]";
  }
  out << "}}";
  return out.str();
}

std::string tracker_json(Protocol protocol, const TrackerReport& r) {
  std::ostringstream out;
  out << "{\"name\":" << base::json_string(r.name) << ",\"sequences\":" << r.sequences;
  if (r.overall) {
    out << ",\"frames\":" << r.overall->frames << "," << score_members_json(protocol, *r.overall)
        << ",\"precision_curve\":" << json_curve(r.overall->curves.precision)
        << ",\"success_curve\":" << json_curve(r.overall->curves.success);
    out << ",\"per_sequence\":{";
    for (std::size_t i = 0; i < r.per_sequence.size(); ++i) {
      out << (i ? "," : "") << base::json_string(r.per_sequence[i].first) << ":{"
          << score_members_json(protocol, r.per_sequence[i].second) << "}";
    }
    out << "},\"attributes\":{";
    bool first = true;
    for (const auto& [attribute, entry] : r.attributes) {
      out << (first ? "" : ",") << base::json_string(attribute) << ":{"
          << score_members_json(protocol, entry.score) << ",\"sequences\":" << entry.sequences
          << "}";
      first = false;
    }
    out << "}";
  }
  if (r.reset) {
    out << ",\"accuracy\":" << base::json_number(r.reset->accuracy)
        << ",\"robustness\":" << base::json_number(r.reset->robustness)
        << ",\"failures\":" << r.reset->failures
        << ",\"failures_per_100_frames\":" << base::json_number(r.reset->failures_per_100_frames)
        << ",\"eao\":" << base::json_number(r.reset->eao) << ",\"eao_interval\":["
        << r.reset->interval.low << "," << r.reset->interval.high << "]";
  }
  if (r.long_term) out << long_term_json(*r.long_term);
  if (!r.skipped.empty()) {
    out << ",\"skipped\":[";
    for (std::size_t i = 0; i < r.skipped.size(); ++i) {
      out << (i ? "," : "") << "{\"sequence\":" << base::json_string(r.skipped[i].sequence)
          << ",\"reason\":" << base::json_string(r.skipped[i].reason) << "}";
    }
    out << "]";
  }
  out << "}";
  return out.str();
}

// Precision, recall and F over the sequences with confidences; each return's delay at the best
// F's threshold.
std::optional<TrackerReport::LongTerm> score_long_term(const Dataset& dataset,
                                                       const TrackerResults& results) {
  std::vector<LongTermCurves> curves;
  std::vector<const SequenceTruth*> truths;
  for (const SequenceTruth& truth : dataset.sequences) {
    const auto confidence = results.confidence.find(truth.name);
    if (confidence == results.confidence.end()) continue;
    curves.push_back(long_term_curves(truth, results.boxes.at(truth.name), confidence->second));
    truths.push_back(&truth);
  }
  if (curves.empty()) return std::nullopt;
  std::vector<const LongTermCurves*> all;
  for (const LongTermCurves& c : curves) all.push_back(&c);
  TrackerReport::LongTerm lt{long_term_score(all), curves.size(), {}};
  for (const SequenceTruth* truth : truths) {
    std::vector<Reacquisition> returns =
        reacquisitions(*truth, results.boxes.at(truth->name), results.confidence.at(truth->name),
                       lt.score.threshold);
    if (!returns.empty()) lt.returns.emplace_back(truth->name, std::move(returns));
  }
  return lt;
}

void print_long_term(std::ostream& out, const std::vector<TrackerReport>& reports) {
  out << "long-term, over confidence thresholds (returns: re-acquired within 30 frames / all)\n"
      << std::left << std::setw(24) << "tracker" << std::right << std::setw(6) << "seqs"
      << std::setw(8) << "P" << std::setw(8) << "R" << std::setw(8) << "F" << std::setw(8) << "tau"
      << std::setw(10) << "returns"
      << "\n";
  for (const TrackerReport& r : reports) {
    if (!r.long_term) continue;
    const TrackerReport::LongTerm& lt = *r.long_term;
    std::size_t returns = 0;
    std::size_t quick = 0;
    for (const auto& [sequence, list] : lt.returns) {
      returns += list.size();
      quick += static_cast<std::size_t>(
          std::count_if(list.begin(), list.end(),
                        [](const Reacquisition& x) { return x.delay && *x.delay <= 30; }));
    }
    out << std::left << std::setw(24) << r.name << std::right << std::setw(6) << lt.sequences
        << std::fixed << std::setprecision(4) << std::setw(8) << lt.score.precision_at
        << std::setw(8) << lt.score.recall_at << std::setw(8) << lt.score.f_score
        << std::setprecision(2) << std::setw(8) << lt.score.threshold << std::setw(10)
        << (std::to_string(quick) + "/" + std::to_string(returns)) << "\n";
    for (const auto& [sequence, list] : lt.returns) {
      out << "    " << sequence << ": re-acquired";
      for (const Reacquisition& x : list) {
        out << " " << (x.delay ? std::to_string(*x.delay) : "never") << " (frame " << x.returned + 1
            << ")";
      }
      out << "\n";
    }
  }
  out.unsetf(std::ios::fixed);
}

double ranking_key(const TrackerReport& r) {
  if (r.overall) return r.overall->sr + 1e-6 * r.overall->pr;
  return r.reset ? r.reset->eao - 10.0 : -100.0;
}

}  // namespace

std::string score_members_json(Protocol protocol, const Score& score) {
  std::string out;
  for (const MetricKey& key : metric_keys(protocol)) {
    if (!out.empty()) out += ",";
    out += base::json_string(key.name) + ":" + base::json_number(score.*key.field);
  }
  return out;
}

TrackerReport score_tracker(const Dataset& dataset, const TrackerResults& results) {
  TrackerReport report;
  report.name = results.name;
  report.skipped = results.skipped;
  std::map<std::string, SequenceCurves> curves;
  std::vector<const SequenceTruth*> reset_truths;
  std::vector<const std::vector<ResultRow>*> reset_rows;
  for (const SequenceTruth& truth : dataset.sequences) {
    if (const auto boxes = results.boxes.find(truth.name); boxes != results.boxes.end()) {
      curves[truth.name] =
          count_hits(dataset.protocol, measure_frames(dataset.protocol, truth, boxes->second));
      report.per_sequence.emplace_back(truth.name,
                                       score_sequence(dataset.protocol, curves[truth.name]));
    }
    if (const auto rows = results.trajectories.find(truth.name);
        rows != results.trajectories.end()) {
      reset_truths.push_back(&truth);
      reset_rows.push_back(&rows->second);
    }
  }
  report.sequences = std::max(curves.size(), reset_truths.size());
  if (!curves.empty()) {
    std::vector<const SequenceCurves*> all;
    for (const auto& entry : report.per_sequence) all.push_back(&curves[entry.first]);
    report.overall = score_sequences(dataset.protocol, all);
    for (const auto& [attribute, members] : dataset.attributes) {
      std::vector<const SequenceCurves*> subset;
      for (const std::string& name : members) {
        if (const auto c = curves.find(name); c != curves.end()) subset.push_back(&c->second);
      }
      if (subset.empty()) continue;
      report.attributes[attribute] = {score_sequences(dataset.protocol, subset), subset.size()};
    }
  }
  if (!reset_truths.empty()) report.reset = score_reset_runs(reset_truths, reset_rows);
  report.long_term = score_long_term(dataset, results);
  return report;
}

void rank(std::vector<TrackerReport>& reports) {
  std::stable_sort(reports.begin(), reports.end(),
                   [](const TrackerReport& a, const TrackerReport& b) {
                     return ranking_key(a) > ranking_key(b);
                   });
}

void print_table(std::ostream& out, Protocol protocol, const std::vector<TrackerReport>& reports) {
  const std::vector<MetricKey> keys = metric_keys(protocol);
  out << std::left << std::setw(4) << "#" << std::setw(20) << "tracker" << std::right
      << std::setw(6) << "seqs" << std::setw(9) << "frames";
  for (const MetricKey& key : keys) out << std::setw(8) << key.name;
  out << std::setw(8) << "A" << std::setw(8) << "R" << std::setw(8) << "EAO"
      << "\n";
  int place = 1;
  for (const TrackerReport& r : reports) {
    out << std::left << std::setw(4) << place++ << std::setw(20) << r.name << std::right
        << std::setw(6) << r.sequences << std::setw(9) << (r.overall ? r.overall->frames : 0)
        << std::fixed << std::setprecision(4);
    for (const MetricKey& key : keys) {
      out << std::setw(8) << (r.overall ? (*r.overall).*key.field : std::nan(""));
    }
    if (r.reset) {
      out << std::setw(8) << r.reset->accuracy << std::setw(8) << std::setprecision(2)
          << r.reset->robustness << std::setw(8) << std::setprecision(4) << r.reset->eao;
    } else {
      out << std::setw(8) << "-" << std::setw(8) << "-" << std::setw(8) << "-";
    }
    out << "\n";
    for (const TrackerResults::Skipped& s : r.skipped) {
      out << "    skipped " << s.sequence << ": " << s.reason << "\n";
    }
  }
  out.unsetf(std::ios::fixed);
  if (std::any_of(reports.begin(), reports.end(),
                  [](const TrackerReport& r) { return r.long_term.has_value(); }))
    print_long_term(out, reports);
}

std::string to_json(Protocol protocol, const std::vector<TrackerReport>& reports) {
  std::string out = "{\"protocol\":" + base::json_string(to_string(protocol)) + ",\"trackers\":[";
  for (std::size_t i = 0; i < reports.size(); ++i)
    out += (i ? "," : "") + tracker_json(protocol, reports[i]);
  return out + "]}\n";
}

}  // namespace rgbt::eval
