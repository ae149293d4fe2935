// DIR/history.jsonl of a calibration: its first line the settings it was started with, then one
// line per finished evaluation, appended and flushed as it finishes, so a killed calibration loses
// at most the evaluations that were running. A resumed calibration reads the finished ones back
// and never runs them again; it refuses a history written with other settings. A result that is no
// evaluation but costs a simulation (the controls start's tensile test) is kept as a named record,
// so a resume does not run it again either.
#pragma once

#include "calibration/envelope.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace calibration {

struct Evaluation {
  int index = 0;
  std::vector<double> x;             // the parameters, in the order of the settings' names (SI)
  double objective = 0.0;            // Eq. 9
  std::vector<EnvelopePoint> points; // each test's result
  double wall_s = 0.0;
  int packing = 0;                   // 0: the calibration's packing; k > 0: replicate k (seed + k), for the scatter
  // With --replicates R: the envelope on replicate packings 1 .. R-1 as well (points is packing
  // 0's); the objective is Eq. 9 of the mean peaks (mean_envelope).
  std::vector<std::vector<EnvelopePoint>> replicate_points;
};

// The envelope an evaluation is scored by: its points, with each peak sigma_1 the mean over the
// packings it ran on (the points themselves without replicates).
std::vector<EnvelopePoint> mean_envelope(const Evaluation& e);

class History {
public:
  // Starts DIR/history.jsonl, or with `resume` reads it back (an absent file starts afresh). Throws
  // dem::InputError if the file exists without `resume`, or if it was written with other settings.
  // The settings' "budget" alone may differ: the k-th proposal depends only on the evaluations
  // before it, so a resumed calibration given more envelopes continues the same sequence (up to
  // the batch the smaller budget cut short); the file then carries the new budget.
  // A history that is not the `writer` (MPI ranks but the first) reads the file and keeps its
  // evaluations in memory only.
  History(const std::filesystem::path& file, const nlohmann::json& settings, bool resume, bool writer = true);
  void append(const Evaluation& e);
  const std::vector<Evaluation>& evaluations() const { return evaluations_; }
  // A named record ({"record": name, "value": ...} in the file); nullptr if there is none.
  const nlohmann::json* record(const std::string& name) const;
  void add_record(const std::string& name, const nlohmann::json& value);

private:
  std::filesystem::path file_;
  bool writer_ = true;
  std::vector<Evaluation> evaluations_;
  std::vector<std::pair<std::string, nlohmann::json>> records_;
};

nlohmann::json to_json(const Evaluation& e);
nlohmann::json point_to_json(const EnvelopePoint& p);  // SI, exact
EnvelopePoint point_from_json(const nlohmann::json& j);
nlohmann::json points_to_json(const std::vector<EnvelopePoint>& points);  // an envelope, point by point
std::vector<EnvelopePoint> points_from_json(const nlohmann::json& a);
Evaluation evaluation_from_json(const nlohmann::json& j);

}  // namespace calibration
