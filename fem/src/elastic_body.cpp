#include "fem/elastic_body.hpp"

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <stdexcept>

namespace fem {

using namespace dealii;

namespace {

// A vector field given as a C++ function, as deal.II's Function<3> (boundary interpolation).
class FieldFunction : public Function<3> {
public:
  explicit FieldFunction(VectorField f) : Function<3>(3), f_(std::move(f)) {}
  double value(const Point& x, unsigned c) const override { return f_(x)[c]; }
  void vector_value(const Point& x, dealii::Vector<double>& v) const override {
    const Vector3 u = f_(x);
    for (unsigned c = 0; c < 3; ++c) v[c] = u[c];
  }

private:
  VectorField f_;
};

// Cauchy stress sigma = lambda tr(eps) I + 2 mu eps of the displacement gradient, for output, with
// each cell's own material.
class StressPostprocessor : public DataPostprocessorTensor<3> {
public:
  explicit StressPostprocessor(std::function<const ElasticMaterial&(types::material_id)> material)
      : DataPostprocessorTensor<3>("stress_Pa", update_gradients), material_(std::move(material)) {}
  void evaluate_vector_field(const DataPostprocessorInputs::Vector<3>& in,
                             std::vector<dealii::Vector<double>>& out) const override {
    const ElasticMaterial& m = material_(in.template get_cell<3>()->material_id());
    const double lambda_ = m.lambda(), mu_ = m.mu();
    for (unsigned q = 0; q < in.solution_gradients.size(); ++q) {
      Tensor<2, 3> grad;
      for (unsigned i = 0; i < 3; ++i) grad[i] = in.solution_gradients[q][i];
      const Tensor<2, 3> eps = 0.5 * (grad + transpose(grad));
      const double tr = trace(eps);
      for (unsigned i = 0; i < 3; ++i)
        for (unsigned j = 0; j < 3; ++j)
          out[q][Tensor<2, 3>::component_to_unrolled_index(TableIndices<2>(i, j))] =
              2.0 * mu_ * eps[i][j] + (i == j ? lambda_ * tr : 0.0);
    }
  }

private:
  std::function<const ElasticMaterial&(types::material_id)> material_;
};

}  // namespace

ElasticBody::ElasticBody(const Triangulation<3>& mesh, unsigned degree, const ElasticMaterial& material)
    : mesh_(mesh), material_(material), fe_(FE_Q<3>(degree), 3), mapping_(degree), dof_handler_(mesh) {
  if (degree < 1 || degree > 2) throw std::invalid_argument("fem: element degree must be 1 or 2");
  if (!(material.E > 0.0) || !(material.nu > -1.0 && material.nu < 0.5))
    throw std::invalid_argument("fem: need E > 0 and -1 < nu < 0.5");
}

void ElasticBody::set_body_force(VectorField f) { body_force_ = std::move(f); }

void ElasticBody::add_displacement(types::boundary_id id, VectorField u, const ComponentMask& components) {
  displacements_.push_back({id, std::move(u), components});
}

void ElasticBody::add_traction(types::boundary_id id, VectorField t) { tractions_.push_back({id, std::move(t)}); }

void ElasticBody::add_pressure(types::boundary_id id, double p) { pressures_.emplace_back(id, p); }

double ElasticBody::boundary_area(types::boundary_id id) const {
  const QGauss<2> face_quadrature(fe_.degree + 1);
  FEFaceValues<3> face_values(mapping_, fe_, face_quadrature, update_JxW_values);
  double area = 0.0;
  for (const auto& cell : dof_handler_.active_cell_iterators())
    for (const auto& face : cell->face_iterators()) {
      if (!face->at_boundary() || face->boundary_id() != id) continue;
      face_values.reinit(cell, face);
      for (unsigned q = 0; q < face_quadrature.size(); ++q) area += face_values.JxW(q);
    }
  return area;
}

void ElasticBody::add_vertex_constraint(const Point& x, unsigned component, double value, types::material_id material) {
  vertex_constraints_.push_back({x, component, value, material});
}

void ElasticBody::hold_in_plane_rigid_modes(types::boundary_id id) { in_plane_held_.push_back(id); }

void ElasticBody::tie_component(types::boundary_id follower, types::boundary_id leader, unsigned component) {
  if (component > 2 || follower == leader) throw std::invalid_argument("fem: a tie needs a component 0..2 and two different faces");
  ties_.push_back({follower, leader, component});
}

void ElasticBody::make_constraints(bool homogeneous, AffineConstraints<double>& c) const {
  c.clear();
  DoFTools::make_hanging_node_constraints(dof_handler_, c);
  for (const Displacement& d : displacements_) {
    if (homogeneous)
      VectorTools::interpolate_boundary_values(mapping_, dof_handler_, d.id, Functions::ZeroFunction<3>(3), c, d.mask);
    else
      VectorTools::interpolate_boundary_values(mapping_, dof_handler_, d.id, FieldFunction(d.u), c, d.mask);
  }
  const double scale = GridTools::diameter(mesh_);
  for (const VertexConstraint& v : vertex_constraints_) {
    bool found = false;
    for (const auto& cell : dof_handler_.active_cell_iterators()) {
      if (v.material != numbers::invalid_material_id && cell->material_id() != v.material) continue;
      for (unsigned k = 0; k < cell->n_vertices() && !found; ++k) {
        if (cell->vertex(k).distance(v.x) > 1e-9 * scale) continue;
        const types::global_dof_index dof = cell->vertex_dof_index(k, v.component);
        if (!c.is_constrained(dof)) {
          c.add_line(dof);
          c.set_inhomogeneity(dof, homogeneous ? 0.0 : v.value);
        }
        found = true;
      }
      if (found) break;
    }
    if (!found) throw std::runtime_error("fem: no mesh vertex at the constrained point");
  }
  if (!ties_.empty() || !in_plane_held_.empty()) {
    std::vector<Point> support(dof_handler_.n_dofs());
    DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support);
    add_ties(c, scale, support);
    add_in_plane_rigid_mode_constraints(c, support);
  }
  c.close();
}

// The dofs of one component on the faces of a boundary, each once.
std::vector<types::global_dof_index> ElasticBody::face_dofs(types::boundary_id id, unsigned component) const {
  std::vector<types::global_dof_index> out, dofs(fe_.n_dofs_per_face());
  std::vector<bool> seen(dof_handler_.n_dofs(), false);
  for (const auto& cell : dof_handler_.active_cell_iterators())
    for (const auto& face : cell->face_iterators()) {
      if (!face->at_boundary() || face->boundary_id() != id) continue;
      face->get_dof_indices(dofs);
      for (const auto d : dofs)
        if (!seen[d] && dof_component_[d] == component) {
          seen[d] = true;
          out.push_back(d);
        }
    }
  return out;
}

// The tie constraints u_follower = u_leader (one component), dof by dof: the two faces carry the
// same support points because the touching bodies were refined alike from one coarse geometry.
void ElasticBody::add_ties(AffineConstraints<double>& c, double scale, const std::vector<Point>& support) const {
  const double tol = 1e-9 * scale;
  const auto by_x = [&](auto a, auto b) { return support[a][0] < support[b][0]; };
  for (const Tie& t : ties_) {
    const auto follower = face_dofs(t.follower, t.component);
    auto leader = face_dofs(t.leader, t.component);
    if (follower.empty() || follower.size() != leader.size())
      throw std::runtime_error("fem: tied faces " + std::to_string(t.follower) + " and " + std::to_string(t.leader) +
                               " do not carry matching dofs");
    std::sort(leader.begin(), leader.end(), by_x);  // the partner search is a sweep over a window in x
    for (const auto f : follower) {
      const Point& x = support[f];
      auto j = std::lower_bound(leader.begin(), leader.end(), x[0] - tol,
                                [&](auto d, double v) { return support[d][0] < v; });
      types::global_dof_index partner = numbers::invalid_dof_index;
      for (; j != leader.end() && support[*j][0] <= x[0] + tol; ++j)
        if (support[*j].distance(x) < tol) {
          partner = *j;
          break;
        }
      if (partner == numbers::invalid_dof_index)
        throw std::runtime_error("fem: a dof of tied face " + std::to_string(t.follower) + " has no partner on face " +
                                 std::to_string(t.leader));
      if (c.is_constrained(f)) continue;  // held already (a support or a vertex constraint)
      c.add_line(f);
      c.add_entry(f, partner, 1.0);
    }
  }
}

// Sum u_x = 0, sum u_y = 0, sum (x u_y - y u_x) = 0 over the face's dofs. Three masters are
// eliminated: u_x at dof a, u_y at dofs b and c (x_b != x_c). With m the masters and s the rest,
// the rows read C m + D s = 0, C = [[1, 0, 0], [0, 1, 1], [-y_a, x_b, x_c]]; solved by hand:
// m_a = -Sx, m_c = (x_b Sy - S3 - y_a Sx) / (x_c - x_b), m_b = -Sy - m_c, where Sx, Sy, S3 are the
// three sums over the non-masters (S3 = sum x u_y - y u_x).
void ElasticBody::add_in_plane_rigid_mode_constraints(AffineConstraints<double>& c, const std::vector<Point>& support) const {
  for (const auto id : in_plane_held_) {
    const auto ux = face_dofs(id, 0), uy = face_dofs(id, 1);
    if (ux.size() < 3 || uy.size() != ux.size())
      throw std::runtime_error("fem: face " + std::to_string(id) + " has too few dofs to hold its rigid modes");
    const auto a = ux.front(), b = uy.front();
    auto c_it = std::max_element(uy.begin(), uy.end(),
                                 [&](auto p, auto q) { return std::abs(support[p][0] - support[b][0]) < std::abs(support[q][0] - support[b][0]); });
    const auto cc = *c_it;
    const double xb = support[b][0], xc = support[cc][0], ya = support[a][1];
    if (!(std::abs(xc - xb) > 0.0)) throw std::runtime_error("fem: face " + std::to_string(id) + " has no extent in x");
    for (const auto d : {a, b, cc})
      if (c.is_constrained(d)) throw std::runtime_error("fem: a face with held rigid modes must have free in-plane dofs");
    // Coefficients of each non-master in Sx, Sy and S3.
    std::vector<std::pair<types::global_dof_index, std::array<double, 3>>> rest;
    for (const auto d : ux)
      if (d != a) rest.push_back({d, {{1.0, 0.0, -support[d][1]}}});
    for (const auto d : uy)
      if (d != b && d != cc) rest.push_back({d, {{0.0, 1.0, support[d][0]}}});
    c.add_line(a);
    c.add_line(cc);
    c.add_line(b);
    for (const auto& [d, k] : rest) {
      const double m_a = -k[0];
      const double m_c = (xb * k[1] - k[2] - ya * k[0]) / (xc - xb);
      c.add_entry(a, d, m_a);
      c.add_entry(cc, d, m_c);
      c.add_entry(b, d, -k[1] - m_c);
    }
  }
}

void ElasticBody::setup_system() {
  dof_handler_.distribute_dofs(fe_);
  dof_component_.assign(dof_handler_.n_dofs(), 0);
  std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    cell->get_dof_indices(dofs);
    for (unsigned i = 0; i < dofs.size(); ++i)
      dof_component_[dofs[i]] = static_cast<unsigned char>(fe_.system_to_component_index(i).first);
  }
  make_constraints(false, constraints_);
  make_constraints(true, homogeneous_constraints_);
  DynamicSparsityPattern dsp(dof_handler_.n_dofs());
  DoFTools::make_sparsity_pattern(dof_handler_, dsp, constraints_, false);
  sparsity_.copy_from(dsp);
  system_matrix_.reinit(sparsity_);
  DynamicSparsityPattern full(dof_handler_.n_dofs());
  DoFTools::make_sparsity_pattern(dof_handler_, full);
  full_sparsity_.copy_from(full);
  full_matrix_.reinit(full_sparsity_);
  system_rhs_.reinit(dof_handler_.n_dofs());
  full_rhs_.reinit(dof_handler_.n_dofs());
  solution_.reinit(dof_handler_.n_dofs());
  factored_ = false;
}

void ElasticBody::set_cell_material(types::material_id id, const ElasticMaterial& m) {
  for (auto& [i, material] : cell_materials_)
    if (i == id) {
      material = m;
      return;
    }
  cell_materials_.emplace_back(id, m);
}

const ElasticMaterial& ElasticBody::material_of(types::material_id id) const {
  for (const auto& [i, material] : cell_materials_)
    if (i == id) return material;
  return material_;
}

void ElasticBody::assemble_system() {
  const QGauss<3> quadrature(fe_.degree + 1);
  const QGauss<2> face_quadrature(fe_.degree + 1);
  FEValues<3> fe_values(mapping_, fe_, quadrature, update_values | update_gradients | update_quadrature_points | update_JxW_values);
  FEFaceValues<3> face_values(mapping_, fe_, face_quadrature,
                               update_values | update_quadrature_points | update_normal_vectors | update_JxW_values);
  const unsigned n = fe_.n_dofs_per_cell();
  FullMatrix<double> cell_matrix(n, n);
  dealii::Vector<double> cell_rhs(n);
  std::vector<types::global_dof_index> dofs(n);
  const FEValuesExtractors::Vector u(0);
  system_matrix_ = 0.0;
  full_matrix_ = 0.0;
  system_rhs_ = 0.0;
  full_rhs_ = 0.0;
  std::vector<SymmetricTensor<2, 3>> eps(n);
  std::vector<double> div(n);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    fe_values.reinit(cell);
    cell_matrix = 0.0;
    cell_rhs = 0.0;
    const ElasticMaterial& m = material_of(cell->material_id());
    const double lambda = m.lambda(), mu = m.mu();
    for (unsigned q = 0; q < quadrature.size(); ++q) {
      for (unsigned i = 0; i < n; ++i) {
        eps[i] = fe_values[u].symmetric_gradient(i, q);
        div[i] = fe_values[u].divergence(i, q);
      }
      const double jxw = fe_values.JxW(q);
      for (unsigned i = 0; i < n; ++i)
        for (unsigned j = 0; j < n; ++j)
          cell_matrix(i, j) += (2.0 * mu * scalar_product(eps[i], eps[j]) + lambda * div[i] * div[j]) * jxw;
      if (body_force_) {
        const Vector3 f = body_force_(fe_values.quadrature_point(q));
        for (unsigned i = 0; i < n; ++i) cell_rhs(i) += fe_values[u].value(i, q) * f * jxw;
      }
    }
    for (const auto& face : cell->face_iterators()) {
      if (!face->at_boundary()) continue;
      for (const Traction& t : tractions_) {
        if (face->boundary_id() != t.id) continue;
        face_values.reinit(cell, face);
        for (unsigned q = 0; q < face_quadrature.size(); ++q) {
          const Vector3 tq = t.t(face_values.quadrature_point(q));
          for (unsigned i = 0; i < n; ++i) cell_rhs(i) += face_values[u].value(i, q) * tq * face_values.JxW(q);
        }
      }
      for (const auto& [id, pressure] : pressures_) {
        if (face->boundary_id() != id) continue;
        face_values.reinit(cell, face);
        for (unsigned q = 0; q < face_quadrature.size(); ++q) {
          const Vector3 tq = -pressure * face_values.normal_vector(q);
          for (unsigned i = 0; i < n; ++i) cell_rhs(i) += face_values[u].value(i, q) * tq * face_values.JxW(q);
        }
      }
    }
    cell->get_dof_indices(dofs);
    constraints_.distribute_local_to_global(cell_matrix, cell_rhs, dofs, system_matrix_, system_rhs_);
    full_matrix_.add(dofs, cell_matrix);
    full_rhs_.add(dofs, cell_rhs);
  }
  factored_ = false;
}

void ElasticBody::solve() {
  if (!factored_) {
    solver_.initialize(system_matrix_);
    factored_ = true;
  }
  solution_ = system_rhs_;
  solver_.solve(solution_);
  constraints_.distribute(solution_);
}

void ElasticBody::solve_homogeneous(const dealii::Vector<double>& load, dealii::Vector<double>& x) const {
  if (!factored_) throw std::logic_error("fem: solve() must come first (it factors the matrix)");
  // Loads on constrained dofs go straight to the supports; those rows carry zero displacement.
  x = load;
  homogeneous_constraints_.condense(x);
  for (types::global_dof_index i = 0; i < x.size(); ++i)
    if (homogeneous_constraints_.is_constrained(i)) x[i] = 0.0;
  solver_.solve(x);
  homogeneous_constraints_.distribute(x);
}

Vector3 ElasticBody::displacement_at(const Point& x) const {
  dealii::Vector<double> v(3);
  VectorTools::point_value(mapping_, dof_handler_, solution_, x, v);
  return Vector3({v[0], v[1], v[2]});
}

Vector3 ElasticBody::reaction(types::boundary_id id) const {
  return reaction(id, solution_, dealii::Vector<double>(solution_.size()));
}

Vector3 ElasticBody::reaction(types::boundary_id id, const dealii::Vector<double>& u, const dealii::Vector<double>& load) const {
  dealii::Vector<double> residual(u.size());
  full_matrix_.vmult(residual, u);
  residual -= full_rhs_;
  residual -= load;
  Vector3 sum;
  for (unsigned c = 0; c < 3; ++c)
    for (const auto dof : face_dofs(id, c)) sum[c] += residual[dof];
  return sum;
}

std::vector<double> ElasticBody::normal_traction(types::boundary_id id) const {
  const QGauss<2> face_quadrature(fe_.degree + 1);
  FEFaceValues<3> face_values(mapping_, fe_, face_quadrature, update_gradients | update_normal_vectors);
  const FEValuesExtractors::Vector u(0);
  std::vector<Tensor<2, 3>> grad(face_quadrature.size());
  std::vector<double> out;
  for (const auto& cell : dof_handler_.active_cell_iterators())
    for (const auto& face : cell->face_iterators()) {
      if (!face->at_boundary() || face->boundary_id() != id) continue;
      face_values.reinit(cell, face);
      face_values[u].get_function_gradients(solution_, grad);
      const ElasticMaterial& m = material_of(cell->material_id());
      for (unsigned q = 0; q < face_quadrature.size(); ++q) {
        const Tensor<2, 3> eps = 0.5 * (grad[q] + transpose(grad[q]));
        const Tensor<1, 3>& n = face_values.normal_vector(q);
        out.push_back(m.lambda() * trace(eps) + 2.0 * m.mu() * (n * (eps * n)));
      }
    }
  return out;
}

Vector3 ElasticBody::applied_traction_resultant(types::boundary_id id) const {
  const QGauss<2> face_quadrature(fe_.degree + 1);
  FEFaceValues<3> face_values(mapping_, fe_, face_quadrature, update_quadrature_points | update_JxW_values);
  Vector3 sum;
  for (const auto& cell : dof_handler_.active_cell_iterators())
    for (const auto& face : cell->face_iterators()) {
      if (!face->at_boundary() || face->boundary_id() != id) continue;
      face_values.reinit(cell, face);
      for (const Traction& t : tractions_)
        if (t.id == id)
          for (unsigned q = 0; q < face_quadrature.size(); ++q)
            sum += t.t(face_values.quadrature_point(q)) * face_values.JxW(q);
    }
  return sum;
}

double ElasticBody::l2_error(const VectorField& exact) const {
  dealii::Vector<float> per_cell(mesh_.n_active_cells());
  VectorTools::integrate_difference(mapping_, dof_handler_, solution_, FieldFunction(exact), per_cell,
                                    QGauss<3>(fe_.degree + 2), VectorTools::L2_norm);
  return VectorTools::compute_global_error(mesh_, per_cell, VectorTools::L2_norm);
}

void ElasticBody::output_results(const std::string& vtu_file) const { output_results(vtu_file, solution_); }

void ElasticBody::output_results(const std::string& vtu_file, const dealii::Vector<double>& solution_) const {
  DataOut<3> out;
  out.attach_dof_handler(dof_handler_);
  const std::vector<std::string> names(3, "displacement_m");
  const std::vector<DataComponentInterpretation::DataComponentInterpretation> kinds(
      3, DataComponentInterpretation::component_is_part_of_vector);
  out.add_data_vector(solution_, names, DataOut<3>::type_dof_data, kinds);
  const StressPostprocessor stress([this](types::material_id id) -> const ElasticMaterial& { return material_of(id); });
  out.add_data_vector(solution_, stress);
  out.build_patches(mapping_, fe_.degree, DataOut<3>::curved_inner_cells);
  std::ofstream f(vtu_file);
  if (!f) throw std::runtime_error("fem: cannot write '" + vtu_file + "'");
  out.write_vtu(f);
}

}  // namespace fem
