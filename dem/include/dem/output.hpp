// Output a run leaves behind: VTK XML fields (.vtu particles and bonds) tied together by a .pvd that
// ParaView opens as one time series, CSV histories with units in the column names, the crack log.
#pragma once

#include "dem/simulation.hpp"
#include "dem/laboratory_test.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace dem {

// Particles as VTK points: radius_m, displacement_m, velocity_m_s, force_N, broken_bonds.
void write_particles_vtu(const std::filesystem::path& path, const Simulation& sim);
// Bonds and contacts carrying force as VTK lines: state (0 bonded, 1 cohesionless, 2 residual),
// normal_force_N, and the failure mode of bonds that broke (0 none, 1 tensile, 2 shear).
void write_contacts_vtu(const std::filesystem::path& path, const Simulation& sim);

// A .pvd collection rewritten after every frame, so it is valid even if the run is killed.
class PvdSeries {
public:
  struct Entry {
    double time;
    int part;
    std::string file;
  };
  explicit PvdSeries(std::filesystem::path path) : path_(std::move(path)) {}
  void add(double time, int part, const std::string& file);
  void write() const;
  const std::vector<Entry>& entries() const { return entries_; }
  void restore(std::vector<Entry> e) {  // a resumed run continues the series
    entries_ = std::move(e);
    write();
  }

private:
  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

void write_history_csv(const std::filesystem::path& path, const std::vector<HistoryRow>& rows);
void write_failures_csv(const std::filesystem::path& path, const std::vector<FailureEvent>& events);

}  // namespace dem
