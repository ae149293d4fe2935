#include "fem/axisymmetric_cylinder.hpp"

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <array>
#include <cmath>
#include <stdexcept>

namespace fem {

using namespace dealii;

namespace {

// Boundary ids of subdivided_hyper_rectangle with colorize: r = 0, r = R, z = 0, z = H.
constexpr types::boundary_id axis = 0, bottom_face = 2, top_face = 3;

class AxisymmetricCylinder {
public:
  explicit AxisymmetricCylinder(const AxisymmetricCylinderProblem& p)
      : p_(p), fe_(FE_Q<2>(p.degree), 2), dof_handler_(triangulation_) {}

  AxisymmetricCylinderResult run() {
    make_grid();
    setup_system();
    assemble_system();
    solve();
    AxisymmetricCylinderResult r;
    r.strain_energy = 0.5 * matrix_.matrix_norm_square(solution_);
    const double delta = p_.axial_strain * p_.height;
    const double force = 2.0 * r.strain_energy / delta;
    r.apparent_modulus = force / (M_PI * p_.radius * p_.radius) / p_.axial_strain;
    r.n_dofs = dof_handler_.n_dofs();
    r.n_cells = triangulation_.n_active_cells();
    return r;
  }

private:
  // Square cells of R x R, refined globally, then graded towards the two platen edges.
  void make_grid() {
    GridGenerator::subdivided_hyper_rectangle(triangulation_, {1, 2}, Point<2>(0.0, 0.0),
                                              Point<2>(p_.radius, p_.height), true);
    triangulation_.refine_global(p_.global_refinements);
    const std::array<Point<2>, 2> edges = {Point<2>(p_.radius, 0.0), Point<2>(p_.radius, p_.height)};
    for (unsigned k = 0; k < p_.edge_refinements; ++k) {
      for (const auto& cell : triangulation_.active_cell_iterators())
        for (const unsigned v : cell->vertex_indices())
          for (const Point<2>& e : edges)
            if (cell->vertex(v).distance(e) < 1e-12 * p_.height) cell->set_refine_flag();
      triangulation_.execute_coarsening_and_refinement();
    }
  }

  void setup_system() {
    dof_handler_.distribute_dofs(fe_);
    constraints_.clear();
    DoFTools::make_hanging_node_constraints(dof_handler_, constraints_);
    const FEValuesExtractors::Scalar u_r(0), u_z(1);
    const ComponentMask radial = fe_.component_mask(u_r), axial = fe_.component_mask(u_z);
    const ComponentMask both(2, true);
    VectorTools::interpolate_boundary_values(dof_handler_, axis, Functions::ZeroFunction<2>(2), constraints_, radial);
    const double delta = p_.axial_strain * p_.height;
    VectorTools::interpolate_boundary_values(dof_handler_, bottom_face, Functions::ZeroFunction<2>(2), constraints_,
                                             p_.bonded_ends ? both : axial);
    VectorTools::interpolate_boundary_values(dof_handler_, top_face,
                                             Functions::ConstantFunction<2>(std::vector<double>{0.0, -delta}),
                                             constraints_, p_.bonded_ends ? both : axial);
    constraints_.close();
    DynamicSparsityPattern dsp(dof_handler_.n_dofs());
    DoFTools::make_sparsity_pattern(dof_handler_, dsp, constraints_, false);
    sparsity_.copy_from(dsp);
    system_matrix_.reinit(sparsity_);
    DynamicSparsityPattern all(dof_handler_.n_dofs());
    DoFTools::make_sparsity_pattern(dof_handler_, all);
    unconstrained_sparsity_.copy_from(all);
    matrix_.reinit(unconstrained_sparsity_);
    rhs_.reinit(dof_handler_.n_dofs());
    solution_.reinit(dof_handler_.n_dofs());
  }

  // a(u, v) with the 2 pi r weight. `matrix_` is the unconstrained stiffness (for the energy),
  // `system_matrix_` the one with the constraints eliminated.
  void assemble_system() {
    const QGauss<2> quadrature(p_.degree + 1);
    FEValues<2> fe_values(fe_, quadrature, update_values | update_gradients | update_quadrature_points | update_JxW_values);
    const unsigned n = fe_.n_dofs_per_cell();
    FullMatrix<double> cell_matrix(n, n);
    Vector<double> cell_rhs(n);
    std::vector<types::global_dof_index> dofs(n);
    const double lambda = p_.E * p_.nu / ((1.0 + p_.nu) * (1.0 - 2.0 * p_.nu));
    const double mu = p_.E / (2.0 * (1.0 + p_.nu));
    const FEValuesExtractors::Vector displacement(0);
    std::vector<std::array<double, 4>> strain(n);  // (rr, zz, hoop, engineering rz) of each shape function
    for (const auto& cell : dof_handler_.active_cell_iterators()) {
      fe_values.reinit(cell);
      cell_matrix = 0.0;
      cell_rhs = 0.0;
      for (const unsigned q : fe_values.quadrature_point_indices()) {
        const double r = fe_values.quadrature_point(q)[0];
        const double weight = 2.0 * M_PI * r * fe_values.JxW(q);
        for (unsigned i = 0; i < n; ++i) {
          const Tensor<2, 2> g = fe_values[displacement].gradient(i, q);
          const Tensor<1, 2> v = fe_values[displacement].value(i, q);
          strain[i] = {g[0][0], g[1][1], v[0] / r, g[0][1] + g[1][0]};
        }
        for (unsigned i = 0; i < n; ++i) {
          const auto& a = strain[i];
          const double trace_a = a[0] + a[1] + a[2];
          for (unsigned j = 0; j < n; ++j) {
            const auto& b = strain[j];
            const double trace_b = b[0] + b[1] + b[2];
            cell_matrix(i, j) += (lambda * trace_a * trace_b + 2.0 * mu * (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) +
                                  mu * a[3] * b[3]) * weight;
          }
        }
      }
      cell->get_dof_indices(dofs);
      constraints_.distribute_local_to_global(cell_matrix, cell_rhs, dofs, system_matrix_, rhs_);
      for (unsigned i = 0; i < n; ++i)
        for (unsigned j = 0; j < n; ++j) matrix_.add(dofs[i], dofs[j], cell_matrix(i, j));
    }
  }

  void solve() {
    SparseDirectUMFPACK direct;
    direct.initialize(system_matrix_);
    direct.vmult(solution_, rhs_);
    constraints_.distribute(solution_);
  }

  AxisymmetricCylinderProblem p_;
  Triangulation<2> triangulation_;
  FESystem<2> fe_;
  DoFHandler<2> dof_handler_;
  AffineConstraints<double> constraints_;
  SparsityPattern sparsity_, unconstrained_sparsity_;
  SparseMatrix<double> system_matrix_, matrix_;
  Vector<double> rhs_, solution_;
};

}  // namespace

AxisymmetricCylinderResult solve_axisymmetric_cylinder(const AxisymmetricCylinderProblem& problem) {
  if (!(problem.radius > 0.0) || !(problem.height > 0.0) || !(problem.E > 0.0) || !(problem.nu > -1.0) ||
      !(problem.nu < 0.5) || !(problem.axial_strain != 0.0))
    throw std::invalid_argument("axisymmetric cylinder: needs R, H, E > 0, -1 < nu < 0.5 and a non-zero strain");
  AxisymmetricCylinder c(problem);
  return c.run();
}

}  // namespace fem
