#include "dem/run_checkpoint.hpp"

#include "dem/state_io.hpp"

#include <fstream>
#include <stdexcept>

namespace dem {

namespace {
// v2: walls carry glue_shear; v3: history rows carry the gauge; v4: wall relief, lateral boundary
// by name; v5: bond moments (effect bond_moments) in the contact list.
constexpr const char* format = "rockdem checkpoint v5";
}  // namespace

void write_run_checkpoint(const std::filesystem::path& file, const std::string& fingerprint, int frame,
                          const PvdSeries& pvd, const LaboratoryTest& test) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    StateWriter w(f);
    w.tag(format);
    w.value(fingerprint);
    w.value(frame);
    w.value(static_cast<std::uint64_t>(pvd.entries().size()));
    for (const auto& e : pvd.entries()) {
      w.value(e.time);
      w.value(e.part);
      w.value(e.file);
    }
    test.save_state(w);
    if (!f) throw std::runtime_error("cannot write checkpoint '" + tmp.string() + "'");
  }
  std::filesystem::rename(tmp, file);
}

bool read_run_checkpoint(const std::filesystem::path& file, const std::string& fingerprint, int& frame, PvdSeries& pvd,
                         LaboratoryTest& test) {
  if (!std::filesystem::exists(file)) return false;
  std::ifstream f(file, std::ios::binary);
  StateReader r(f);
  r.tag(format);
  std::string written_with;
  r.value(written_with);
  if (written_with != fingerprint)
    throw std::runtime_error("checkpoint '" + file.string() + "' was written with other input parameters");
  r.value(frame);
  std::uint64_t n = 0;
  r.value(n);
  if (n > (std::uint64_t(1) << 24)) throw std::runtime_error("checkpoint '" + file.string() + "': corrupt VTK series");
  std::vector<PvdSeries::Entry> entries(n);
  for (auto& e : entries) {
    r.value(e.time);
    r.value(e.part);
    r.value(e.file);
  }
  pvd.restore(std::move(entries));
  test.load_state(r);
  return true;
}

}  // namespace dem
