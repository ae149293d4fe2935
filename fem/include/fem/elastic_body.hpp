// Linear elasticity of a 3-D body with deal.II, after the tutorial's step-8: one class, one problem,
//   setup_system()    degrees of freedom (FE_Q^3 of degree 1 or 2), constraints, sparsity;
//   assemble_system() a(u, v) = int 2 mu eps(u) : eps(v) + lambda div u div v, with body force and
//                     boundary tractions on the right-hand side;
//   solve()           UMFPACK: the matrix is factored once and every later right-hand side (the
//                     platen's surface compliance, issue 4) is a back-substitution;
//   output_results()  .vtu with the displacement and the stress tensor for ParaView.
// Used for the steel platens (coupling/fem_platen.hpp) and for the continuum reference solutions of the
// specimen (verification). SI units throughout: m, Pa, N.
#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace fem {

using Point = dealii::Point<3>;
using Vector3 = dealii::Tensor<1, 3>;
using VectorField = std::function<Vector3(const Point&)>;

struct ElasticMaterial {
  double E = 200e9;  // Pa (steel)
  double nu = 0.3;
  double lambda() const { return E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)); }
  double mu() const { return E / (2.0 * (1.0 + nu)); }
};

class ElasticBody {
public:
  // The mesh must outlive the body. degree: 1 (Q1) or 2 (Q2); the geometry follows a mapping of
  // the same degree, so curved boundaries (a cylinder's hull) converge with the element.
  ElasticBody(const dealii::Triangulation<3>& mesh, unsigned degree, const ElasticMaterial& material);

  // Problem definition, before setup_system().
  // Cells whose material_id is `id` take `m` instead of the body's material (a specimen between
  // steel platens in one mesh, bonded at the shared faces).
  void set_cell_material(dealii::types::material_id id, const ElasticMaterial& m);
  void set_body_force(VectorField f);  // N/m^3
  void add_displacement(dealii::types::boundary_id id, VectorField u, const dealii::ComponentMask& components);
  void add_traction(dealii::types::boundary_id id, VectorField t);  // N/m^2, on the surface
  // Uniform pressure p (Pa, compression positive) along the discrete surface's own normal, so a
  // polygonal (Q1) hull carries exactly -p n.
  void add_pressure(dealii::types::boundary_id id, double p);
  double boundary_area(dealii::types::boundary_id id) const;  // m^2, of the discrete surface
  // A single vertex's displacement component (removes rigid-body modes of a body held by
  // tractions and frictionless supports). Throws if no vertex lies within 1e-9 of `x` (relative).
  // `material`: only a vertex of a cell of that material (where separate bodies touch, one point
  // is a vertex of each).
  void add_vertex_constraint(const Point& x, unsigned component, double value,
                             dealii::types::material_id material = dealii::numbers::invalid_material_id);
  // Two faces of separate bodies that touch (make_cylinder_stack): each dof of `follower` takes the
  // `component` of the dof at the same support point of `leader`; the other components stay free.
  // With the faces' normal as the component this is a frictionless interface that cannot open
  // (bilateral): exact for a frictionless contact as long as the normal traction there stays
  // compressive everywhere (normal_traction() says whether it does). Throws unless every dof of
  // the follower face finds its partner.
  void tie_component(dealii::types::boundary_id follower, dealii::types::boundary_id leader, unsigned component);
  // The rigid modes of a body that slides on frictionless supports normal to z (a specimen tied
  // to its platens by tie_component(.., 2)): over the dofs of face `id`, the mean u_x, the mean
  // u_y and the mean spin x u_y - y u_x are held at zero. For a load and mesh symmetric about the
  // axis these means vanish anyway, so the constraints carry no load; unlike vertex constraints
  // they need no vertex on the axis (a coarse cylinder has none).
  void hold_in_plane_rigid_modes(dealii::types::boundary_id id);

  void setup_system();
  void assemble_system();
  void solve();
  void output_results(const std::string& vtu_file) const;
  void output_results(const std::string& vtu_file, const dealii::Vector<double>& displacement) const;

  // The factored operator for further loads: x = K^-1 load with the same supports held at zero
  // displacement (superposition: the platen's surface compliance is built from such solves).
  void solve_homogeneous(const dealii::Vector<double>& load, dealii::Vector<double>& x) const;
  unsigned dof_component(dealii::types::global_dof_index i) const { return dof_component_[i]; }

  const dealii::DoFHandler<3>& dof_handler() const { return dof_handler_; }
  const dealii::MappingQ<3>& mapping() const { return mapping_; }
  const dealii::FESystem<3>& fe() const { return fe_; }
  const dealii::Vector<double>& solution() const { return solution_; }
  const dealii::Vector<double>& system_rhs() const { return system_rhs_; }
  const ElasticMaterial& material() const { return material_; }

  Vector3 displacement_at(const Point& x) const;
  // Sum over the dofs of a boundary of the residual K u - f of the unconstrained system: the force
  // the supports exert on the body there, N (exact FE balance with the applied loads).
  Vector3 reaction(dealii::types::boundary_id id) const;
  // The same for a displacement field u under extra nodal loads `load` (superposed solutions).
  Vector3 reaction(dealii::types::boundary_id id, const dealii::Vector<double>& u, const dealii::Vector<double>& load) const;
  // sigma n . n (Pa, tension positive; n the outward normal) at every face quadrature point of a
  // boundary, from the solution's stress in the cells that own the faces.
  std::vector<double> normal_traction(dealii::types::boundary_id id) const;
  // Integral of the prescribed tractions over a boundary, N.
  Vector3 applied_traction_resultant(dealii::types::boundary_id id) const;
  // || u_h - u ||_L2 over the body, m.
  double l2_error(const VectorField& exact) const;
  std::size_t n_dofs() const { return dof_handler_.n_dofs(); }

private:
  void make_constraints(bool homogeneous, dealii::AffineConstraints<double>& c) const;
  void add_ties(dealii::AffineConstraints<double>& c, double scale, const std::vector<Point>& support) const;
  std::vector<dealii::types::global_dof_index> face_dofs(dealii::types::boundary_id id, unsigned component) const;

  const dealii::Triangulation<3>& mesh_;
  ElasticMaterial material_;
  std::vector<std::pair<dealii::types::material_id, ElasticMaterial>> cell_materials_;
  const ElasticMaterial& material_of(dealii::types::material_id id) const;
  dealii::FESystem<3> fe_;
  dealii::MappingQ<3> mapping_;
  dealii::DoFHandler<3> dof_handler_;

  VectorField body_force_;
  struct Displacement {
    dealii::types::boundary_id id;
    VectorField u;
    dealii::ComponentMask mask;
  };
  struct Traction {
    dealii::types::boundary_id id;
    VectorField t;
  };
  struct VertexConstraint {
    Point x;
    unsigned component;
    double value;
    dealii::types::material_id material;
  };
  struct Tie {
    dealii::types::boundary_id follower, leader;
    unsigned component;
  };
  std::vector<Tie> ties_;
  std::vector<dealii::types::boundary_id> in_plane_held_;
  void add_in_plane_rigid_mode_constraints(dealii::AffineConstraints<double>& c, const std::vector<Point>& support) const;
  std::vector<Displacement> displacements_;
  std::vector<Traction> tractions_;
  std::vector<std::pair<dealii::types::boundary_id, double>> pressures_;
  std::vector<VertexConstraint> vertex_constraints_;

  dealii::AffineConstraints<double> constraints_, homogeneous_constraints_;
  dealii::SparsityPattern sparsity_, full_sparsity_;
  dealii::SparseMatrix<double> system_matrix_, full_matrix_;  // constrained / unconstrained
  dealii::Vector<double> system_rhs_, full_rhs_, solution_;
  std::vector<unsigned char> dof_component_;
  dealii::SparseDirectUMFPACK solver_;
  bool factored_ = false;
};

}  // namespace fem
