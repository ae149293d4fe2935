#include "coupling/fem_platen.hpp"

#include <deal.II/grid/grid_tools.h>

#include "fem/cylinder_mesh.hpp"

#include <deal.II/fe/mapping.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace coupling {

using dealii::types::global_dof_index;

PlatenCompliance::PlatenCompliance(const PlatenSpec& spec) : spec_(spec) {
  fem::CylinderMeshSpec m;
  m.radius = spec.radius;
  m.axial_cells = std::max(1u, static_cast<unsigned>(std::lround(spec.thickness / spec.radius)));
  m.refinements = spec.refinements;
  if (spec.below_specimen) {
    m.z_bottom = spec.contact_z - spec.thickness;
    m.z_top = spec.contact_z;
    contact_id_ = fem::top_face;
    back_id_ = fem::bottom_face;
  } else {
    m.z_bottom = spec.contact_z;
    m.z_top = spec.contact_z + spec.thickness;
    contact_id_ = fem::bottom_face;
    back_id_ = fem::top_face;
  }
  if (spec.mesh_file.empty()) {
    fem::make_cylinder_mesh(mesh_, m);
  } else {
    fem::CylinderMeshSpec read;
    fem::read_cylinder_msh(mesh_, spec.mesh_file, spec.refinements, read);
    spec_.radius = read.radius;
    spec_.thickness = read.z_top - read.z_bottom;
    const double z_shift = (spec.below_specimen ? spec.contact_z - spec_.thickness : spec.contact_z) - read.z_bottom;
    dealii::GridTools::shift(dealii::Tensor<1, 3>({0.0, 0.0, z_shift}), mesh_);
  }
  body_ = std::make_unique<fem::ElasticBody>(mesh_, spec.degree, spec.material);
  body_->add_displacement(back_id_, [](const fem::Point&) { return fem::Vector3(); }, dealii::ComponentMask(3, true));
  body_->setup_system();
  body_->assemble_system();
  body_->solve();  // factors the matrix (no load: zero solution)

  const auto& dh = body_->dof_handler();
  face_index_.assign(dh.n_dofs(), -1);
  std::vector<global_dof_index> dofs(body_->fe().n_dofs_per_face());
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& cell : dh.active_cell_iterators())
    for (const auto& face : cell->face_iterators()) {
      if (!face->at_boundary() || face->boundary_id() != contact_id_) continue;
      face->get_dof_indices(dofs);
      for (const auto d : dofs)
        if (face_index_[d] < 0) {
          face_index_[d] = static_cast<int>(face_dofs_.size());
          face_dofs_.push_back(d);
        }
      FaceCell fc{cell, 1e300, -1e300, 1e300, -1e300};
      for (unsigned v = 0; v < face->n_vertices(); ++v) {
        fc.x0 = std::min(fc.x0, face->vertex(v)[0]);
        fc.x1 = std::max(fc.x1, face->vertex(v)[0]);
        fc.y0 = std::min(fc.y0, face->vertex(v)[1]);
        fc.y1 = std::max(fc.y1, face->vertex(v)[1]);
      }
      // A curved (Q2-mapped) hull edge can bulge beyond the vertices.
      const double pad = 0.05 * std::max(fc.x1 - fc.x0, fc.y1 - fc.y0);
      fc.x0 -= pad; fc.x1 += pad; fc.y0 -= pad; fc.y1 += pad;
      x0 = std::min(x0, fc.x0); x1 = std::max(x1, fc.x1);
      y0 = std::min(y0, fc.y0); y1 = std::max(y1, fc.y1);
      face_cells_.push_back(fc);
    }
  bins_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(face_cells_.size()))));
  bin_x0_ = x0;
  bin_y0_ = y0;
  bin_size_ = std::max(x1 - x0, y1 - y0) / bins_ * (1.0 + 1e-12);
  bin_cells_.assign(static_cast<std::size_t>(bins_) * bins_, {});
  for (std::size_t k = 0; k < face_cells_.size(); ++k) {
    const FaceCell& fc = face_cells_[k];
    const int i0 = std::clamp(static_cast<int>((fc.x0 - x0) / bin_size_), 0, bins_ - 1);
    const int i1 = std::clamp(static_cast<int>((fc.x1 - x0) / bin_size_), 0, bins_ - 1);
    const int j0 = std::clamp(static_cast<int>((fc.y0 - y0) / bin_size_), 0, bins_ - 1);
    const int j1 = std::clamp(static_cast<int>((fc.y1 - y0) / bin_size_), 0, bins_ - 1);
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) bin_cells_[static_cast<std::size_t>(j) * bins_ + i].push_back(static_cast<int>(k));
  }

  // Surface compliance: one back-substitution per face dof.
  const std::size_t n_face = face_dofs_.size();
  compliance_.resize(static_cast<Eigen::Index>(n_face), static_cast<Eigen::Index>(n_face));
  dealii::Vector<double> load(dh.n_dofs()), x(dh.n_dofs());
  for (std::size_t j = 0; j < n_face; ++j) {
    load = 0.0;
    load[face_dofs_[j]] = 1.0;
    body_->solve_homogeneous(load, x);
    for (std::size_t i = 0; i < n_face; ++i) compliance_(i, j) = x[face_dofs_[i]];
  }
}

PlatenCompliance::Stencil PlatenCompliance::locate(double x, double y) const {
  Stencil st;
  const int i = std::clamp(static_cast<int>((x - bin_x0_) / bin_size_), 0, bins_ - 1);
  const int j = std::clamp(static_cast<int>((y - bin_y0_) / bin_size_), 0, bins_ - 1);
  const dealii::Point<3> p(x, y, spec_.contact_z);
  const auto& fe = body_->fe();
  std::vector<global_dof_index> dofs(fe.n_dofs_per_cell());
  for (const int k : bin_cells_[static_cast<std::size_t>(j) * bins_ + i]) {
    const FaceCell& fc = face_cells_[k];
    if (x < fc.x0 || x > fc.x1 || y < fc.y0 || y > fc.y1) continue;
    dealii::Point<3> unit;
    try {
      unit = body_->mapping().transform_real_to_unit_cell(fc.cell, p);
    } catch (const dealii::Mapping<3>::ExcTransformationFailed&) {
      continue;
    }
    if (!dealii::GeometryInfo<3>::is_inside_unit_cell(unit, 1e-9)) continue;
    fc.cell->get_dof_indices(dofs);
    for (unsigned a = 0; a < dofs.size(); ++a) {
      const int fi = face_index_[dofs[a]];
      if (fi < 0) continue;
      const double w = fe.shape_value_component(a, unit, fe.system_to_component_index(a).first);
      if (w != 0.0) {
        st.index.push_back(fi);
        st.weight.push_back(w);
      }
    }
    return st;
  }
  return st;  // outside the platen: no stencil (no contact possible)
}

dealii::Vector<double> PlatenCompliance::nodal_loads(const std::vector<Stencil>& points,
                                                     const std::vector<Eigen::Vector3d>& f) const {
  dealii::Vector<double> load(body_->n_dofs());
  for (std::size_t k = 0; k < points.size(); ++k)
    for (std::size_t a = 0; a < points[k].index.size(); ++a) {
      const global_dof_index d = face_dofs_[points[k].index[a]];
      load[d] += points[k].weight[a] * f[k][body_->dof_component(d)];
    }
  return load;
}

void PlatenCompliance::displacements(const std::vector<Stencil>& load_points, const std::vector<Eigen::Vector3d>& loads,
                                     const std::vector<Stencil>& at, std::vector<Eigen::Vector3d>& u) const {
  const std::size_t m = face_dofs_.size();
  Eigen::VectorXd F = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m));
  for (std::size_t k = 0; k < load_points.size(); ++k)
    for (std::size_t a = 0; a < load_points[k].index.size(); ++a) {
      const int fi = load_points[k].index[a];
      F[fi] += load_points[k].weight[a] * loads[k][body_->dof_component(face_dofs_[fi])];
    }
  const Eigen::VectorXd U = compliance_ * F;
  u.assign(at.size(), Eigen::Vector3d::Zero());
  for (std::size_t k = 0; k < at.size(); ++k)
    for (std::size_t a = 0; a < at[k].index.size(); ++a) {
      const int fi = at[k].index[a];
      u[k][body_->dof_component(face_dofs_[fi])] += at[k].weight[a] * U[fi];
    }
}

double PlatenCompliance::max_point_compliance() const { return compliance_.diagonal().maxCoeff(); }

Eigen::Vector3d PlatenCompliance::ram_reaction(const std::vector<Stencil>& points,
                                               const std::vector<Eigen::Vector3d>& loads) const {
  const dealii::Vector<double> load = nodal_loads(points, loads);
  dealii::Vector<double> u(load.size());
  body_->solve_homogeneous(load, u);
  const fem::Vector3 r = body_->reaction(back_id_, u, load);
  return Eigen::Vector3d(r[0], r[1], r[2]);
}

void PlatenCompliance::write_vtu(const std::string& file, const std::vector<Stencil>& points,
                                 const std::vector<Eigen::Vector3d>& loads, const Eigen::Vector3d& ram) const {
  const dealii::Vector<double> load = nodal_loads(points, loads);
  dealii::Vector<double> u(load.size());
  body_->solve_homogeneous(load, u);
  for (global_dof_index d = 0; d < u.size(); ++d) u[d] += ram[body_->dof_component(d)];
  body_->output_results(file, u);
}

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

FemPlatenHook::FemPlatenHook(dem::Simulation& sim, std::size_t wall, const dem::Parameters& p)
    : wall_(wall), interval_(std::max(1, p.platens.update_interval)) {
  const auto t0 = std::chrono::steady_clock::now();
  dem::Wall& w = sim.walls()[wall];
  if (w.shape != dem::WallShape::plane || std::abs(std::abs(w.normal.z()) - 1.0) > 1e-12)
    throw std::invalid_argument("FEM platens replace horizontal plane walls only");
  PlatenSpec spec;
  spec.radius = 0.5 * (p.platens.diameter > 0.0 ? p.platens.diameter : p.specimen.diameter);
  spec.thickness = p.platens.thickness;
  spec.contact_z = w.point.z();
  spec.below_specimen = w.normal.z() > 0.0;
  spec.degree = static_cast<unsigned>(p.platens.element_degree);
  spec.refinements = static_cast<unsigned>(p.platens.refinements);
  spec.material = {p.platens.E, p.platens.nu};
  spec.mesh_file = p.platens.mesh_file;
  platen_ = std::make_unique<PlatenCompliance>(spec);
  if (platen_->spec().radius < 0.5 * p.specimen.diameter * (1.0 - 1e-9))
    throw std::invalid_argument("platens.mesh_file: the platen's radius " + std::to_string(platen_->spec().radius * 1e3) +
                          " mm is smaller than the specimen's (valid: at least " +
                          std::to_string(0.5 * p.specimen.diameter * 1e3) + " mm)");
  const std::size_t n = sim.particles().size();
  w.surface_offset.assign(n, dem::Vec3::Zero());
  w.surface_rate.assign(n, dem::Vec3::Zero());
  w.record_forces = true;
  ram0_ = w.point;
  // The surface moves under the sphere forces of the last update, and the spheres answer through
  // their wall springs k = pi E_c R: a fixed-point iteration u <- C F(u) with F ~ F0 - k u, which
  // overshoots and oscillates once k C > 1 (a point load on a fine face mesh). Relaxing each update
  // by omega = 1 / (1 + k_max C_max) makes the iteration a contraction with the same fixed point.
  const double r_max = *std::max_element(sim.particles().radius.begin(), sim.particles().radius.end());
  relaxation_ = 1.0 / (1.0 + dem::wall_normal_stiffness(w.E_c, r_max) * platen_->max_point_compliance());
  setup_s_ = seconds_since(t0);
}

void FemPlatenHook::apply(dem::Simulation& sim) {
  if (sim.step_count() % interval_ == 0) update(sim);
}

void FemPlatenHook::update(dem::Simulation& sim) {
  const auto t0 = std::chrono::steady_clock::now();
  dem::Wall& w = sim.walls()[wall_];
  const dem::Particles& s = sim.particles();
  loaded_.clear();
  load_stencils_.clear();
  loads_.clear();
  std::vector<PlatenCompliance::Stencil> at;
  at.reserve(w.candidates.size());
  for (const std::int32_t i : w.candidates) {
    // Contact points sit on the face as the ram has carried it; the platen frame moves with the ram.
    const dem::Vec3 x = s.position[i] - w.point;
    at.push_back(platen_->locate(x.x() + ram0_.x(), x.y() + ram0_.y()));
    if (w.force_from_particle.size() == s.size() && w.force_from_particle[i].squaredNorm() > 0.0) {
      loaded_.push_back(i);
      load_stencils_.push_back(at.back());
      loads_.push_back(w.force_from_particle[i]);
    }
  }
  std::vector<Eigen::Vector3d> u;
  platen_->displacements(load_stencils_, loads_, at, u);
  const double span = interval_ * sim.time_step();
  for (std::size_t k = 0; k < at.size(); ++k) {
    const std::int32_t i = w.candidates[k];
    // Relaxed update: see relaxation_ in the constructor.
    const dem::Vec3 next = w.surface_offset[i] + relaxation_ * (u[k] - w.surface_offset[i]);
    w.surface_rate[i] = (next - w.surface_offset[i]) / span;
    w.surface_offset[i] = next;
  }
  update_s_ += seconds_since(t0);
}

Eigen::Vector3d FemPlatenHook::sphere_force_sum() const {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (const auto& l : loads_) f += l;
  return f;
}

Eigen::Vector3d FemPlatenHook::ram_reaction() const { return platen_->ram_reaction(load_stencils_, loads_); }

void FemPlatenHook::write_vtu(const std::string& file, const dem::Simulation& sim) const {
  platen_->write_vtu(file, load_stencils_, loads_, sim.walls()[wall_].point - ram0_);
}

dem::DeformablePlatenFactory fem_platens(std::vector<std::shared_ptr<FemPlatenHook>>* created) {
  return [created](dem::Simulation& sim, std::size_t wall, const dem::Parameters& p) {
    auto hook = std::make_shared<FemPlatenHook>(sim, wall, p);
    if (created) created->push_back(hook);
    return std::static_pointer_cast<dem::ForceHook>(hook);
  };
}

}  // namespace coupling
