#include "calibration/history.hpp"

#include "dem/engine_revision.hpp"
#include "dem/input.hpp"

#include <fstream>

namespace calibration {

using nlohmann::json;

// SI values: a history read back holds the very doubles that were written (a scaled value would
// not round-trip bit for bit).
json point_to_json(const EnvelopePoint& p) {
  return {{"confining_Pa", p.confining_pressure}, {"peak_sigma_1_Pa", p.peak_sigma_1}, {"E_Pa", p.E}, {"nu", p.nu},
          {"strain_at_peak", p.strain_at_peak}, {"steps", p.steps}, {"wall_s", p.wall_s}, {"stop_reason", p.stop_reason}};
}

EnvelopePoint point_from_json(const json& p) {
  EnvelopePoint q;
  q.confining_pressure = p.at("confining_Pa").get<double>();
  q.peak_sigma_1 = p.at("peak_sigma_1_Pa").get<double>();
  q.E = p.at("E_Pa").get<double>();
  q.nu = p.at("nu").get<double>();
  q.strain_at_peak = p.at("strain_at_peak").get<double>();
  q.steps = p.at("steps").get<std::int64_t>();
  q.wall_s = p.at("wall_s").get<double>();
  q.stop_reason = p.at("stop_reason").get<std::string>();
  return q;
}

json points_to_json(const std::vector<EnvelopePoint>& points) {
  json a = json::array();
  for (const EnvelopePoint& p : points) a.push_back(point_to_json(p));
  return a;
}

std::vector<EnvelopePoint> points_from_json(const json& a) {
  std::vector<EnvelopePoint> points;
  for (const json& p : a) points.push_back(point_from_json(p));
  return points;
}

json to_json(const Evaluation& e) {
  json j = {{"evaluation", e.index}, {"x", e.x}, {"objective", e.objective}, {"points", points_to_json(e.points)},
            {"wall_s", e.wall_s}, {"packing", e.packing}};
  if (!e.replicate_points.empty()) {
    json replicates = json::array();
    for (const auto& envelope : e.replicate_points) replicates.push_back(points_to_json(envelope));
    j["replicate_points"] = replicates;
  }
  return j;
}

std::vector<EnvelopePoint> mean_envelope(const Evaluation& e) {
  std::vector<EnvelopePoint> mean = e.points;
  for (std::size_t i = 0; i < mean.size(); ++i) {
    double sum = e.points[i].peak_sigma_1;
    for (const auto& envelope : e.replicate_points) sum += envelope.at(i).peak_sigma_1;
    mean[i].peak_sigma_1 = sum / static_cast<double>(1 + e.replicate_points.size());
  }
  return mean;
}

Evaluation evaluation_from_json(const json& j) {
  Evaluation e;
  e.index = j.at("evaluation").get<int>();
  e.x = j.at("x").get<std::vector<double>>();
  e.objective = j.at("objective").get<double>();
  e.wall_s = j.at("wall_s").get<double>();
  e.packing = j.value("packing", 0);
  e.points = points_from_json(j.at("points"));
  if (j.contains("replicate_points"))
    for (const json& a : j.at("replicate_points")) e.replicate_points.push_back(points_from_json(a));
  return e;
}

History::History(const std::filesystem::path& file, const json& given_settings, bool resume, bool writer)
    : file_(file), writer_(writer) {
  if (!writer && !resume) return;  // the writer checked and started the file
  // The engine's revision is part of the settings: runs of another revision are other realizations.
  // The caller's, where it gives one (the revision of its base parameters, dem::engine_revision_of);
  // else the newest.
  json settings = given_settings;
  if (!settings.contains("engine_revision")) settings["engine_revision"] = dem::engine_revision;
  const bool exists = std::filesystem::exists(file);
  if (exists && !resume)
    throw dem::InputError("'" + file.string() + "' exists; continue it with --resume or give another --out");
  if (exists) {
    std::ifstream in(file);
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      if (line.empty()) continue;
      json j;
      try {
        j = json::parse(line);
      } catch (const json::exception&) {
        // A kill while appending can leave a torn last line: it is an evaluation that did not finish.
        if (in.peek() == EOF) break;
        throw dem::InputError("'" + file.string() + "' line " + std::to_string(number) + " is not JSON");
      }
      if (number == 1) {
        auto but_budget = [](json x) {
          if (x.is_object()) x.erase("budget");
          return x;
        };
        if (!j.contains("settings") || but_budget(j["settings"]) != but_budget(settings))
          throw dem::InputError("'" + file.string() +
                                "' was written with other settings (target, stage, bounds, packing, engine revision, ...); "
                                "--resume needs the same command (only calibrate's --budget may change)");
        continue;
      }
      if (j.contains("record"))
        records_.emplace_back(j.at("record").get<std::string>(), j.at("value"));
      else
        evaluations_.push_back(evaluation_from_json(j));
    }
    if (!writer) return;
    // Rewrite without a torn tail so appends start on a fresh line.
    std::ofstream out(file, std::ios::trunc);
    out << json{{"settings", settings}}.dump() << "\n";
    // (Records come before the evaluations, as they do when written: they are made at the start.)
    for (const auto& [name, value] : records_) out << json{{"record", name}, {"value", value}}.dump() << "\n";
    for (const Evaluation& e : evaluations_) out << to_json(e).dump() << "\n";
  } else if (writer) {
    std::ofstream out(file);
    if (!out) throw dem::InputError("cannot write '" + file.string() + "'");
    out << json{{"settings", settings}}.dump() << "\n";
  }
}

const json* History::record(const std::string& name) const {
  for (const auto& [n, value] : records_)
    if (n == name) return &value;
  return nullptr;
}

void History::add_record(const std::string& name, const json& value) {
  if (writer_) {
    std::ofstream out(file_, std::ios::app);
    out << json{{"record", name}, {"value", value}}.dump() << "\n";
    out.flush();
  }
  records_.emplace_back(name, value);
}

void History::append(const Evaluation& e) {
  if (writer_) {
    std::ofstream out(file_, std::ios::app);
    out << to_json(e).dump() << "\n";
    out.flush();
  }
  evaluations_.push_back(e);
}

}  // namespace calibration
