#include "report.hpp"

#include "dem/input.hpp"
#include "verification/elastic_probe.hpp"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace verify {

namespace {

std::string html_escape(const std::string& s) {
  std::string o;
  for (const char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

std::string verdict(const Case& c) { return c.judge == Judge::info ? "info" : c.pass ? "pass" : "FAIL"; }

// Writes to `path` through a temporary so that no half-written report is left behind.
void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp);
    f << text;
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

// What the elastic probes changed of the input (elastic_probe_parameters), so a reader of
// report.json sees the strain and rate the E and nu were measured at.
json elastic_probe_inputs(const dem::Parameters& input) {
  const dem::Parameters q = verification::elastic_probe_parameters(input);
  return {{"test.max_strain", q.test.max_strain},
          {"test.strain_rate_per_s", q.test.strain_rate},
          {"seating_strain_before_state_A", 0.5 * q.test.max_strain},
          {"bond_strengths", "lifted out of reach (no failure; Sec. 4.1)"},
          {"equilibrium_unbalanced_force_ratio", 1e-4},
          {"platen_balance_relative", 1e-3}};
}

}  // namespace

void write_reports(const std::string& dir, const std::string& suite_name, const Suite& suite, const Context& ctx,
                   double wall_s) {
  fs::create_directories(dir);
  const int failed = suite.failed();
  const std::size_t n = suite.cases().size();
  json cases = json::array();
  for (const Case& c : suite.cases())
    cases.push_back({{"name", c.name}, {"quantity", c.quantity}, {"reference", c.reference},
                     {"reference_source", c.reference_source}, {"measured", c.measured}, {"tolerance", c.tolerance},
                     {"tolerance_kind", judge_name(c.judge)}, {"pass", c.pass}, {"wall_s", c.wall_s}});
  json seeds = json::array();
  for (const Specimen& s : ctx.specimens)
    seeds.push_back({{"seed", s.seed}, {"E_GPa", s.frictionless.platen.E * 1e-9}, {"nu", s.frictionless.platen.nu},
                     {"axial_stress_MPa", s.frictionless.axial_stress * 1e-6}, {"wall_s", s.frictionless.wall_s}});
  const json report = {{"suite", suite_name}, {"quick", ctx.quick}, {"cases", cases}, {"n_failed", failed},
                       {"wall_s", wall_s}, {"inputs", json::parse(dem::parameters_as_json(ctx.p))},
                       {"elastic_probe_inputs", elastic_probe_inputs(ctx.p)},
                       {"specimens", seeds}, {"data", ctx.data}};
  std::ostringstream js;
  js << std::setw(2) << report << "\n";
  write_atomically(fs::path(dir) / "report.json", js.str());

  std::ostringstream md;
  md << "# verify --suite " << suite_name << (ctx.quick ? " --quick" : "") << "\n\n"
     << n - failed << " of " << n << " cases pass (" << std::setprecision(3) << wall_s << " s). "
     << "Info rows are reported without pass/fail.\n\n"
     << "| case | quantity | reference | measured | tolerance | result | source |\n|---|---|---|---|---|---|---|\n";
  for (const Case& c : suite.cases())
    md << "| " << c.name << " | " << c.quantity << " | " << std::setprecision(6) << c.reference << " | " << c.measured
       << " | " << c.tolerance << " (" << judge_name(c.judge) << ") | " << (c.pass ? verdict(c) : "**FAIL**") << " | "
       << c.reference_source << " |\n";
  write_atomically(fs::path(dir) / "report.md", md.str());

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>verify --suite " << suite_name << "</title>\n"
    << "<style>body{font-family:sans-serif;max-width:1200px;margin:auto}table{border-collapse:collapse;font-size:12px}"
       "td,th{border:1px solid #ccc;padding:3px 6px}td.FAIL{background:#fcc}td.pass{background:#cfc}td.info{background:#eef}"
       ".plots svg{margin:6px;border:1px solid #ddd}</style></head><body>\n"
    << "<h1>verify --suite " << suite_name << (ctx.quick ? " --quick" : "") << "</h1>\n<p>" << n - failed << " of " << n
    << " cases pass in " << std::setprecision(3) << wall_s << " s; " << ctx.specimens.size()
    << " packings (seeds) of " << ctx.p.specimen.particles << " spheres. Model: Wang &amp; Tonon (2009), E_c = "
    << ctx.p.contact.E_c * 1e-9 << " GPa, K_s/K_n = " << ctx.p.contact.ks_kn << ".</p>\n<div class=\"plots\">\n";
  for (const auto& [stem, plot] : ctx.plots) {
    const std::string svg = verification::svg_chart(plot);
    write_atomically(fs::path(dir) / (stem + ".svg"), svg);
    h << svg;
  }
  h << "</div>\n<h2>Cases</h2>\n<table><tr><th>case</th><th>quantity</th><th>reference</th><th>measured</th>"
       "<th>tolerance</th><th>result</th><th>source</th><th>wall s</th></tr>\n";
  for (const Case& c : suite.cases())
    h << "<tr><td>" << html_escape(c.name) << "</td><td>" << html_escape(c.quantity) << "</td><td>" << std::setprecision(6)
      << c.reference << "</td><td>" << c.measured << "</td><td>" << c.tolerance << " " << judge_name(c.judge)
      << "</td><td class=\"" << verdict(c) << "\">" << verdict(c) << "</td><td>" << html_escape(c.reference_source)
      << "</td><td>" << std::setprecision(3) << c.wall_s << "</td></tr>\n";
  h << "</table>\n<h2>Data behind the plots</h2>\n<pre>" << html_escape(ctx.data.dump(2)) << "</pre>\n</body></html>\n";
  write_atomically(fs::path(dir) / "report.html", h.str());
}

}  // namespace verify
