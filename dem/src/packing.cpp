#include "dem/packing.hpp"

#include "dem/contact_law.hpp"
#include "dem/neighbor_search.hpp"
#include "dem/random.hpp"
#include "dem/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace dem {

void Particles::set_masses(double density, double density_scaling) {
  for (std::size_t i = 0; i < size(); ++i) {
    const double r = radius[i];
    mass[i] = density_scaling * density * 4.0 / 3.0 * pi * r * r * r;
    inertia[i] = 0.4 * mass[i] * r * r;
  }
}

namespace {

double cylinder_volume(const SpecimenParameters& s) {
  return pi * 0.25 * s.diameter * s.diameter * s.height;
}

double sphere_volume(double r) { return 4.0 / 3.0 * pi * r * r * r; }

// Volume of the lens shared by two overlapping spheres at centre distance d.
double lens_volume(double ra, double rb, double d) {
  if (d >= ra + rb) return 0.0;
  if (d <= std::abs(ra - rb)) return sphere_volume(std::min(ra, rb));
  const double h = ra + rb - d;
  return pi * h * h * (d * d + 2.0 * d * (ra + rb) - 3.0 * (ra - rb) * (ra - rb)) / (12.0 * d);
}

// Volume of a sphere's cap beyond a plane at distance h < r from its centre.
double cap_volume(double r, double h) {
  if (h >= r) return 0.0;
  const double delta = r - h;
  return pi * delta * delta * (3.0 * r - delta) / 3.0;
}

// Places spheres of radii `shrink * r` at uniform random points of the cylinder without overlap.
bool place_without_overlap(std::vector<Vec3>& x, const std::vector<double>& r, double shrink,
                           const SpecimenParameters& spec, Random& rng) {
  const double rc = 0.5 * spec.diameter, h = spec.height;
  const double r_max = *std::max_element(r.begin(), r.end()) * shrink;
  const double cell = 2.0 * r_max;
  const int nxy = std::max(1, static_cast<int>(spec.diameter / cell) + 1);
  const int nz = std::max(1, static_cast<int>(h / cell) + 1);
  std::vector<std::vector<int>> grid(static_cast<std::size_t>(nxy) * nxy * nz);
  auto cell_of = [&](const Vec3& p, int& ix, int& iy, int& iz) {
    ix = std::clamp(static_cast<int>((p.x() + rc) / cell), 0, nxy - 1);
    iy = std::clamp(static_cast<int>((p.y() + rc) / cell), 0, nxy - 1);
    iz = std::clamp(static_cast<int>(p.z() / cell), 0, nz - 1);
  };
  x.assign(r.size(), Vec3::Zero());
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double ri = shrink * r[i];
    bool placed = false;
    for (int attempt = 0; attempt < 2000 && !placed; ++attempt) {
      const double rho = (rc - ri) * std::sqrt(rng.uniform());
      const double theta = 2.0 * pi * rng.uniform();
      const Vec3 p(rho * std::cos(theta), rho * std::sin(theta), rng.uniform(ri, h - ri));
      int ix, iy, iz;
      cell_of(p, ix, iy, iz);
      bool free = true;
      for (int dz = -1; dz <= 1 && free; ++dz)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dx = -1; dx <= 1 && free; ++dx) {
            const int cx = ix + dx, cy = iy + dy, cz = iz + dz;
            if (cx < 0 || cy < 0 || cz < 0 || cx >= nxy || cy >= nxy || cz >= nz) continue;
            for (const int j : grid[(static_cast<std::size_t>(cz) * nxy + cy) * nxy + cx]) {
              const double rr = ri + shrink * r[j];
              if ((x[j] - p).squaredNorm() < rr * rr) {
                free = false;
                break;
              }
            }
          }
      if (free) {
        x[i] = p;
        grid[(static_cast<std::size_t>(iz) * nxy + iy) * nxy + ix].push_back(static_cast<int>(i));
        placed = true;
      }
    }
    if (!placed) return false;
  }
  return true;
}

// The unbonded, low-friction packing DEM of Section 2.1.
Parameters packing_dem_parameters(const Parameters& p) {
  Parameters q = p;
  q.contact.friction_angle = std::atan(p.specimen.packing_friction);
  q.contact.residual_friction_ratio = 1.0;
  q.contact.tensile_strength = 0.0;
  q.contact.cohesion = 0.0;
  q.contact.interaction_range = 1.0;
  q.contact.new_contact_distance = NewContactDistance::sum_of_radii;
  q.contact.damping_normal = 0.2;  // dissipates collisions that local damping cannot reach
  q.contact.damping_shear = 0.0;
  q.integration.local_damping = 0.7;
  q.integration.timestep_safety = 0.5;
  q.integration.density_scaling = 1.0;
  q.integration.overlap_limit = 1.0;  // overlaps are large while the radii grow
  return q;
}

void add_container(Simulation& sim, const Parameters& q) {
  const double e = q.contact.E_c, a = q.contact.ks_kn;
  sim.add_wall(make_plane(Vec3(0, 0, 0), Vec3::UnitZ(), e, a, 0.0));
  sim.add_wall(make_plane(Vec3(0, 0, q.specimen.height), -Vec3::UnitZ(), e, a, 0.0));
  sim.add_wall(make_cylinder(Vec3::Zero(), 0.5 * q.specimen.diameter, e, a, 0.0));
}

double max_overlap_ratio(const Simulation& sim) {
  const Particles& s = sim.particles();
  const ContactList& c = sim.contacts();
  double worst = 0.0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const double fn = c.normal_force(k);
    if (fn <= 0.0) continue;
    const double overlap = fn / c.kn(k);
    worst = std::max(worst, overlap / std::min(s.radius[c.a[k]], s.radius[c.b[k]]));
  }
  for (const Wall& w : sim.walls())
    for (const std::int32_t i : w.candidates) {
      Vec3 n;
      const double h = w.gap(s.position[i], n);
      worst = std::max(worst, (s.radius[i] - h) / s.radius[i]);
    }
  return worst;
}

void reorder(Particles& s, const std::vector<std::int32_t>& order) {
  Particles t;
  t.resize(s.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    t.position[k] = s.position[i];
    t.radius[k] = s.radius[i];
    t.mass[k] = s.mass[i];
    t.inertia[k] = s.inertia[i];
  }
  s = std::move(t);
}

}  // namespace

std::vector<double> packing_radii(const SpecimenParameters& spec, std::uint64_t seed) {
  Random rng(seed);
  // Truncation at two standard deviations either side of the mean: mean (1 -+ a) with
  // (1 + a) / (1 - a) = r_max / r_min.
  const double a = (spec.radius_ratio - 1.0) / (spec.radius_ratio + 1.0);
  const double sigma = 0.5 * a;
  std::vector<double> r(spec.particles);
  for (double& ri : r) {
    double v;
    do v = 1.0 + sigma * rng.normal();
    while (v < 1.0 - a || v > 1.0 + a);
    ri = v;
  }
  double volume = 0.0;
  for (const double ri : r) volume += sphere_volume(ri);
  const double scale = std::cbrt((1.0 - spec.porosity) * cylinder_volume(spec) / volume);
  for (double& ri : r) ri *= scale;
  return r;
}

Particles random_packing(const Parameters& p, PackingReport* report, const ProgressCallback& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const SpecimenParameters& spec = p.specimen;
  const std::vector<double> radii = packing_radii(spec, spec.seed);
  Random rng(spec.seed * 0x9E3779B97F4A7C15ULL + 1);

  std::vector<Vec3> x;
  double shrink = 0.5;
  while (!place_without_overlap(x, radii, shrink, spec, rng)) {
    shrink *= 0.9;
    if (shrink < 0.05) throw std::runtime_error("packing: could not place the shrunken spheres in the cylinder");
  }

  const Parameters q = packing_dem_parameters(p);
  Particles s;
  s.resize(radii.size());
  s.position = x;
  // Small growth steps (1.25% of the radius each) keep the overlaps each stage creates, and so the
  // packing DEM's velocities, small.
  const int stages = 40;
  const std::int64_t steps_per_stage = 500;
  std::int64_t total_steps = 0;
  PackingReport rep;

  auto run_stage = [&](double factor, std::int64_t max_steps, bool until_equilibrium) {
    for (std::size_t i = 0; i < s.size(); ++i) s.radius[i] = factor * radii[i];
    s.velocity.assign(s.size(), Vec3::Zero());
    s.angular_velocity.assign(s.size(), Vec3::Zero());
    s.set_masses(spec.density, 1.0);
    Simulation sim(s, ContactList{}, q);
    add_container(sim, q);
    sim.update_time_step();
    std::int64_t done = 0;
    while (done < max_steps) {
      sim.run(250);
      done += 250;
      // A packing looser than jammed keeps rattlers: spheres between contacts feel no force, so
      // local damping (which acts on the net force) cannot stop them and only collisions slow
      // them. Past the first 10^4 cycling steps every sphere is brought to rest each 5000 steps
      // (a quench); a jammed packing is in equilibrium long before and is untouched.
      if (until_equilibrium && done > 10000 && done % 5000 == 0) {
        Particles& moving = sim.particles();
        std::fill(moving.velocity.begin(), moving.velocity.end(), Vec3::Zero());
        std::fill(moving.angular_velocity.begin(), moving.angular_velocity.end(), Vec3::Zero());
      }
      if (until_equilibrium) {
        rep.unbalanced_force_ratio = sim.unbalanced_force_ratio();
        rep.max_overlap_ratio = max_overlap_ratio(sim);
        if (progress && done % 5000 == 0) {
          std::ostringstream os;
          os << "packing: cycling step " << done << ", unbalanced force ratio " << rep.unbalanced_force_ratio
             << ", max overlap " << rep.max_overlap_ratio;
          progress(os.str());
        }
        if (rep.unbalanced_force_ratio < spec.equilibrium_force_ratio) {
          if (rep.max_overlap_ratio < spec.max_overlap_ratio) break;
          // In equilibrium with overlaps above the bound: the spheres are jammed at this porosity
          // and further cycling cannot help.
          if (rep.unbalanced_force_ratio < 1e-2 * spec.equilibrium_force_ratio) return false;
        }
      }
    }
    total_steps += done;
    rep.neighbour_rebuilds += sim.n_neighbour_rebuilds();
    rep.mean_coordination = sim.mean_coordination();
    s.position = sim.particles().position;
    return done < max_steps;
  };

  for (int k = 1; k <= stages; ++k) {
    const double factor = shrink + (1.0 - shrink) * k / stages;
    run_stage(factor, steps_per_stage, false);
    if (progress && k % 10 == 0) {
      std::ostringstream os;
      os << "packing: expansion stage " << k << "/" << stages << " (radius factor " << factor << ")";
      progress(os.str());
    }
  }
  const std::int64_t max_cycles = 400000;
  if (!run_stage(1.0, max_cycles, true)) {
    std::ostringstream os;
    os << "packing did not reach equilibrium with small overlaps (unbalanced force ratio "
       << rep.unbalanced_force_ratio << ", target < " << spec.equilibrium_force_ratio << "; max overlap "
       << rep.max_overlap_ratio << ", target < " << spec.max_overlap_ratio
       << "): raise specimen.porosity or specimen.max_overlap_ratio";
    throw std::runtime_error(os.str());
  }

  // Spatial order: neighbours in space near in memory for the force loop.
  reorder(s, spatial_order(s.position, 2.0 * *std::max_element(radii.begin(), radii.end())));
  s.set_masses(spec.density, p.integration.density_scaling);
  s.reference_position = s.position;

  rep.stages = stages;
  rep.steps = total_steps;
  rep.porosity = packing_porosity(s, spec.diameter, spec.height);
  double vs = 0.0, rmin = 1e300, rmax = 0.0, rsum = 0.0;
  for (const double r : s.radius) {
    vs += sphere_volume(r);
    rmin = std::min(rmin, r);
    rmax = std::max(rmax, r);
    rsum += r;
  }
  rep.nominal_porosity = 1.0 - vs / cylinder_volume(spec);
  rep.mean_radius = rsum / s.size();
  rep.radius_ratio = rmax / rmin;
  rep.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (report) *report = rep;
  return s;
}

Particles fcc_block(double radius, int nx, int ny, int nz) {
  const double a = 2.0 * std::sqrt(2.0) * radius;
  const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  Particles s;
  s.resize(static_cast<std::size_t>(4) * nx * ny * nz);
  std::size_t k = 0;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix)
        for (const Vec3& b : basis) {
          s.position[k] = a * (Vec3(ix, iy, iz) + b);
          s.radius[k] = radius;
          ++k;
        }
  s.reference_position = s.position;
  return s;
}

Particles fcc_cylinder(const SpecimenParameters& spec) {
  const double vol = cylinder_volume(spec);
  const double r = spec.fcc_radius > 0.0
                       ? spec.fcc_radius
                       : std::cbrt(0.7405 * vol / (spec.particles * 4.0 / 3.0 * pi));
  const double a = 2.0 * std::sqrt(2.0) * r;
  const double rc = 0.5 * spec.diameter;
  const int n = static_cast<int>(std::ceil(spec.diameter / a)) + 2;
  const int nz = static_cast<int>(std::ceil(spec.height / a)) + 2;
  const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  Particles s;
  std::vector<Vec3> x;
  const double eps = 1e-9 * r;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = -n / 2; iy <= n / 2; ++iy)
      for (int ix = -n / 2; ix <= n / 2; ++ix)
        for (const Vec3& b : basis) {
          const Vec3 p = a * (Vec3(ix, iy, iz) + b) + Vec3(0, 0, r);
          const double rho = std::hypot(p.x(), p.y());
          if (rho + r <= rc + eps && p.z() + r <= spec.height + eps) x.push_back(p);
        }
  s.resize(x.size());
  s.position = x;
  s.radius.assign(x.size(), r);
  s.reference_position = s.position;
  return s;
}

Particles make_specimen(const Parameters& p, PackingReport* report, const ProgressCallback& progress) {
  Particles s;
  if (!p.specimen.file.empty())
    s = load_packing(p.specimen.file);
  else if (p.specimen.packing == PackingKind::fcc)
    s = fcc_cylinder(p.specimen);
  else
    s = random_packing(p, report, progress);
  s.set_masses(p.specimen.density, p.integration.density_scaling);
  s.reference_position = s.position;
  return s;
}

double packing_porosity(const Particles& s, double diameter, double height) {
  double v = 0.0;
  for (const double r : s.radius) v += sphere_volume(r);
  for (const PairIndex& pr : find_pairs(s.position, s.radius, 1.0, 0.0))
    v -= lens_volume(s.radius[pr.a], s.radius[pr.b], (s.position[pr.a] - s.position[pr.b]).norm());
  const double rc = 0.5 * diameter;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double r = s.radius[i];
    const Vec3& x = s.position[i];
    v -= cap_volume(r, x.z()) + cap_volume(r, height - x.z()) + cap_volume(r, rc - std::hypot(x.x(), x.y()));
  }
  return 1.0 - v / (pi * rc * rc * height);
}

void save_packing(const std::string& path, const Particles& s, const SpecimenParameters& spec) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write packing file '" + path + "'");
  out << "# rockdem packing v1\n";
  out << "# container cylinder diameter_m " << std::setprecision(17) << spec.diameter << " height_m "
      << spec.height << "\n";
  out << "# particles " << s.size() << " porosity " << spec.porosity << " seed " << spec.seed
      << " radius_ratio " << spec.radius_ratio << "\n";
  out << "x_m,y_m,z_m,radius_m\n";
  for (std::size_t i = 0; i < s.size(); ++i)
    out << s.position[i].x() << ',' << s.position[i].y() << ',' << s.position[i].z() << ',' << s.radius[i]
        << '\n';
  if (!out) throw std::runtime_error("error while writing packing file '" + path + "'");
}

Particles load_packing(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("packing file '" + path + "' cannot be opened");
  std::string line;
  std::vector<Vec3> x;
  std::vector<double> r;
  bool header = false;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line.rfind("x_m,y_m,z_m,radius_m", 0) != 0)
        throw std::runtime_error("packing file '" + path + "': expected header 'x_m,y_m,z_m,radius_m'");
      header = true;
      continue;
    }
    std::istringstream ls(line);
    double v[4];
    char comma;
    if (!(ls >> v[0] >> comma >> v[1] >> comma >> v[2] >> comma >> v[3]))
      throw std::runtime_error("packing file '" + path + "' line " + std::to_string(line_no) +
                               ": expected four comma-separated numbers");
    for (const double vi : v)
      if (!std::isfinite(vi))
        throw std::runtime_error("packing file '" + path + "' line " + std::to_string(line_no) +
                                 ": non-finite value");
    if (v[3] <= 0.0)
      throw std::runtime_error("packing file '" + path + "' line " + std::to_string(line_no) +
                               ": radius must be > 0");
    x.emplace_back(v[0], v[1], v[2]);
    r.push_back(v[3]);
  }
  if (x.empty()) throw std::runtime_error("packing file '" + path + "' holds no particles");
  Particles s;
  s.resize(x.size());
  s.position = x;
  s.radius = r;
  s.reference_position = x;
  return s;
}

}  // namespace dem
