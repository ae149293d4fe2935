// A deformable steel platen: the deal.II body of fem/ condensed onto its contact face and coupled
// to the DEM specimen through a plane wall of dem/ whose surface it displaces.
//
// The platen is a cylinder (diameter >= the specimen's, thickness t) in place beside the specimen.
// Its back face is bonded to the loading ram: the wall's `point` is the ram, so the ram's motion
// moves the platen rigidly and the FE solution, with the back face held, is the elastic part.
// The stiffness never changes, so it is factored once and condensed onto the contact face: column j
// of the surface compliance C is the face displacement under a unit load on face dof j. A coupling
// update (every platens.update_interval_steps) is then
//   nodal loads     F_a = sum_i N_a(x_i) f_i        (consistent: face shape functions at the contact points)
//   face motion     u   = C F
//   under sphere i  u_i = sum_a N_a(x_i) u_a        (the wall's surface_offset[i]; its rate for friction)
// relaxed so that the partitioned iteration between the spheres' wall springs and the platen
// compliance converges (FemPlatenHook).
// Sphere-surface contact is the rigid wall's law against the displaced surface (frictionless,
// Coulomb or glued). Platen deflections are microns against millimetre spheres, so the surface
// normal stays the plane's and contact points are located on the undeformed face.
#pragma once

#include "dem/laboratory_test.hpp"
#include "dem/simulation.hpp"
#include "fem/elastic_body.hpp"

#include <Eigen/Core>
#include <deal.II/grid/tria.h>

#include <memory>
#include <string>
#include <vector>

namespace coupling {

struct PlatenSpec {
  double radius = 8e-3;        // m
  double thickness = 10e-3;    // m
  double contact_z = 0.0;      // m, the contact face's plane at set-up
  bool below_specimen = true;  // bottom platen (contact face on top) or top platen
  unsigned degree = 1;
  unsigned refinements = 2;
  fem::ElasticMaterial material;
  // A coarse Gmsh mesh (meshes/; fem::read_cylinder_msh) instead of the generated one: its radius
  // and thickness replace `radius` and `thickness`, and it is placed like the generated platen.
  std::string mesh_file;
};

class PlatenCompliance {
public:
  explicit PlatenCompliance(const PlatenSpec& spec);

  // Face point (x, y on the contact face) -> the face dofs and shape values there.
  struct Stencil {
    std::vector<int> index;       // into the face dofs
    std::vector<double> weight;   // N_a at the point
  };
  Stencil locate(double x, double y) const;
  // Face displacements (m) at the stencils' points under point forces (N, on the platen) at them.
  void displacements(const std::vector<Stencil>& load_points, const std::vector<Eigen::Vector3d>& loads,
                     const std::vector<Stencil>& at, std::vector<Eigen::Vector3d>& u) const;
  // Full FE solution under the loads: the ram's reaction (N, on the platen from the ram), and the
  // field written to a .vtu with the rigid ram translation added to the displacement.
  Eigen::Vector3d ram_reaction(const std::vector<Stencil>& load_points, const std::vector<Eigen::Vector3d>& loads) const;
  void write_vtu(const std::string& file, const std::vector<Stencil>& load_points,
                 const std::vector<Eigen::Vector3d>& loads, const Eigen::Vector3d& ram_displacement) const;

  std::size_t n_face_dofs() const { return face_dofs_.size(); }
  double max_point_compliance() const;  // m/N, largest diagonal entry of C
  std::size_t n_dofs() const { return body_->n_dofs(); }
  const PlatenSpec& spec() const { return spec_; }

private:
  dealii::Vector<double> nodal_loads(const std::vector<Stencil>& points, const std::vector<Eigen::Vector3d>& f) const;

  PlatenSpec spec_;
  dealii::Triangulation<3> mesh_;
  std::unique_ptr<fem::ElasticBody> body_;
  unsigned contact_id_ = 0, back_id_ = 0;
  std::vector<dealii::types::global_dof_index> face_dofs_;
  std::vector<int> face_index_;  // global dof -> face index or -1
  Eigen::MatrixXd compliance_;   // m x m, m/N
  // Contact-face cells binned in x-y for locating points.
  struct FaceCell {
    typename dealii::DoFHandler<3>::active_cell_iterator cell;
    double x0, x1, y0, y1;
  };
  std::vector<FaceCell> face_cells_;
  int bins_ = 1;
  double bin_x0_ = 0.0, bin_y0_ = 0.0, bin_size_ = 1.0;
  std::vector<std::vector<int>> bin_cells_;
};

// The hook that keeps a dem plane wall's surface on the platen's deformed face.
class FemPlatenHook : public dem::ForceHook {
public:
  FemPlatenHook(dem::Simulation& sim, std::size_t wall, const dem::Parameters& p);
  void apply(dem::Simulation& sim) override;
  // Sum of the sphere forces on the platen and the FE ram reaction under the same loads (N).
  Eigen::Vector3d sphere_force_sum() const;
  Eigen::Vector3d ram_reaction() const;
  void write_vtu(const std::string& file, const dem::Simulation& sim) const;
  const PlatenCompliance& compliance() const { return *platen_; }
  double setup_s() const { return setup_s_; }
  double relaxation() const { return relaxation_; }
  double update_s() const { return update_s_; }

private:
  void update(dem::Simulation& sim);
  std::size_t wall_;
  int interval_;
  std::unique_ptr<PlatenCompliance> platen_;
  Eigen::Vector3d ram0_;
  std::vector<std::int32_t> loaded_;        // spheres touching at the last update
  std::vector<PlatenCompliance::Stencil> load_stencils_;
  std::vector<Eigen::Vector3d> loads_;
  double setup_s_ = 0.0, update_s_ = 0.0;
  double relaxation_ = 1.0;
};

// The factory dem's laboratory tests take for platens.type: fem (dem/platens.hpp). The hooks it
// creates are kept in `created` (if given; it must outlive the test) so a program can write their fields.
dem::DeformablePlatenFactory fem_platens(std::vector<std::shared_ptr<FemPlatenHook>>* created = nullptr);

}  // namespace coupling
