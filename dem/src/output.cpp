#include "dem/output.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <iomanip>
#include <stdexcept>

namespace dem {

namespace {

vtkNew<vtkDoubleArray> vector_array(const char* name, std::size_t n) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(static_cast<vtkIdType>(n));
  return a;
}

void write_grid(const std::filesystem::path& path, vtkUnstructuredGrid* grid) {
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetFileName(path.string().c_str());
  w->SetInputData(grid);
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff();
  w->SetCompressorTypeToZLib();
  if (w->Write() != 1) throw std::runtime_error("cannot write VTK file '" + path.string() + "'");
}

}  // namespace

void write_particles_vtu(const std::filesystem::path& path, const Simulation& sim) {
  const Particles& s = sim.particles();
  const std::size_t n = s.size();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkDoubleArray> radius;
  radius->SetName("radius_m");
  radius->SetNumberOfTuples(static_cast<vtkIdType>(n));
  vtkNew<vtkIntArray> broken;
  broken->SetName("broken_bonds");
  broken->SetNumberOfTuples(static_cast<vtkIdType>(n));
  auto disp = vector_array("displacement_m", n);
  auto vel = vector_array("velocity_m_s", n);
  auto force = vector_array("force_N", n);
  grid->Allocate(static_cast<vtkIdType>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const vtkIdType id = static_cast<vtkIdType>(i);
    points->SetPoint(id, s.position[i].data());
    radius->SetValue(id, s.radius[i]);
    broken->SetValue(id, s.broken_bonds[i]);
    const Vec3 u = s.position[i] - s.reference_position[i];
    disp->SetTuple(id, u.data());
    vel->SetTuple(id, s.velocity[i].data());
    force->SetTuple(id, s.force[i].data());
    grid->InsertNextCell(VTK_VERTEX, 1, &id);
  }
  grid->SetPoints(points);
  grid->GetPointData()->AddArray(radius);
  grid->GetPointData()->AddArray(broken);
  grid->GetPointData()->AddArray(disp);
  grid->GetPointData()->AddArray(vel);
  grid->GetPointData()->AddArray(force);
  write_grid(path, grid);
}

void write_contacts_vtu(const std::filesystem::path& path, const Simulation& sim) {
  const Particles& s = sim.particles();
  const ContactList& c = sim.contacts();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(s.size()));
  for (std::size_t i = 0; i < s.size(); ++i) points->SetPoint(static_cast<vtkIdType>(i), s.position[i].data());
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  vtkNew<vtkIntArray> state;
  state->SetName("state");
  vtkNew<vtkDoubleArray> fn;
  fn->SetName("normal_force_N");
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c.state[k] == BondState::separated) continue;
    // Broken contacts stay in the file: they show where the cracks are.
    const vtkIdType ids[2] = {c.a[k], c.b[k]};
    grid->InsertNextCell(VTK_LINE, 2, ids);
    state->InsertNextValue(static_cast<int>(c.state[k]));
    fn->InsertNextValue(c.normal_force(k));
  }
  grid->GetCellData()->AddArray(state);
  grid->GetCellData()->AddArray(fn);
  write_grid(path, grid);
}

void PvdSeries::add(double time, int part, const std::string& file) {
  entries_.push_back({time, part, file});
  write();
}

void PvdSeries::write() const {
  const std::filesystem::path tmp = path_.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    out << std::setprecision(10);
    for (const Entry& e : entries_)
      out << "    <DataSet timestep=\"" << e.time << "\" part=\"" << e.part << "\" file=\"" << e.file << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
    if (!out) throw std::runtime_error("cannot write '" + tmp.string() + "'");
  }
  std::filesystem::rename(tmp, path_);
}

void write_history_csv(const std::filesystem::path& path, const std::vector<HistoryRow>& rows) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
  out << "stage,step,time_s,confining_MPa,axial_strain,axial_stress_top_MPa,axial_stress_bottom_MPa,"
         "lateral_strain,volumetric_strain,love_axial_stress_MPa,love_lateral_stress_MPa,n_tensile_failures,"
         "n_shear_failures,n_residual_slips,kinetic_energy_J,unbalanced_force_ratio,gauge_axial_strain,"
         "gauge_lateral_strain\n";
  out << std::setprecision(10);
  for (const HistoryRow& r : rows)
    out << (r.stage == 0 ? "confinement" : "axial") << ',' << r.step << ',' << r.time << ','
        << r.confining_pressure * 1e-6 << ',' << r.axial_strain << ',' << r.stress_top * 1e-6 << ','
        << r.stress_bottom * 1e-6 << ',' << r.lateral_strain << ',' << r.volumetric_strain << ','
        << r.love_axial_stress * 1e-6 << ',' << r.love_lateral_stress * 1e-6 << ',' << r.n_tensile
        << ',' << r.n_shear << ',' << r.n_residual << ',' << r.kinetic_energy << ',' << r.unbalanced_force_ratio
        << ',' << r.gauge_axial_strain << ',' << r.gauge_lateral_strain << '\n';
}

void write_failures_csv(const std::filesystem::path& path, const std::vector<FailureEvent>& events) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
  out << "step,time_s,particle_a,particle_b,mode,x_m,y_m,z_m\n";
  out << std::setprecision(10);
  for (const FailureEvent& e : events)
    out << e.step << ',' << e.time << ',' << e.a << ',' << e.b << ',' << to_string(e.mode) << ','
        << e.position.x() << ',' << e.position.y() << ',' << e.position.z() << '\n';
}

}  // namespace dem
