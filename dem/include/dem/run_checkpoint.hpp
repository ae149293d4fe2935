// A run's checkpoint file (DIR/checkpoint.bin of `rockdem run`): the fingerprint of the input that
// wrote it, the VTK series written so far, and the laboratory test (dem/laboratory_test.hpp: the
// simulation, the lateral boundary and the protocol's progress). A resumed run continues bit for bit.
#pragma once

#include "dem/laboratory_test.hpp"
#include "dem/output.hpp"

#include <filesystem>
#include <string>

namespace dem {

// Written aside and renamed: a kill while writing leaves the previous checkpoint intact.
void write_run_checkpoint(const std::filesystem::path& file, const std::string& fingerprint, int frame,
                          const PvdSeries& pvd, const LaboratoryTest& test);

// Restores `frame`, `pvd` and `test` from `file`; false if there is no file. Throws if the file was
// written with another input (its fingerprint differs) or by another version of the format.
bool read_run_checkpoint(const std::filesystem::path& file, const std::string& fingerprint, int& frame, PvdSeries& pvd,
                         LaboratoryTest& test);

}  // namespace dem
