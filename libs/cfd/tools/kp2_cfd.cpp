// kp2-cfd: the KP-2's OpenFOAM v1912 high-fidelity source (docs/CFD.md).
//   surface   gmsh surface from the geometry -> multi-solid STL (CFD frame)
//   mesh      one mesh per geometry and level: blockMesh, surfaceFeatureExtract, snappyHexMesh (2 ranks), checkMesh
//   case      one flow case on a copy of that mesh: simpleFoam k-omega SST, result JSON with provenance
//   campaign  maximin-LHS plan over alpha [-20, 30] x beta [0, 20] deg, one case at a time, resumable
//   study     the mesh-study summary from finished case files
#include <cstdlib>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>
#include <regex>
#include <sstream>

#include "vdt/cfd/case.hpp"
#include "vdt/cfd/results.hpp"
#include "vdt/cfd/runner.hpp"
#include "vdt/cfd/surface.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace vdt::cfd;

namespace {

// Where the cases run (meshes and fields, never committed): $VDT_CFD_RUNS, else runs/cfd under the working
// directory (the repository root, where /runs/ is ignored by git).
fs::path runs_root() {
  const char* env = std::getenv("VDT_CFD_RUNS");
  return env && *env ? fs::path(env) : fs::path("runs/cfd");
}

// A path as the result files record it: relative to the working directory when it lies below it, so that a
// committed result names no machine's folders.
std::string portable(const fs::path& p) {
  const fs::path rel = p.lexically_normal().lexically_relative(fs::current_path());
  return !rel.empty() && *rel.begin() != ".." ? rel.string() : p.lexically_normal().string();
}

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

void write_atomic(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  const fs::path tmp = file.parent_path() / ("." + file.filename().string() + ".tmp");
  {
    std::ofstream os(tmp);
    os << text;
    if (!os) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, file);
}

std::string slurp(const fs::path& f) {
  std::ifstream is(f);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

void log_line(const std::string& s) { std::cout << "[" << now_utc() << "] " << s << std::endl; }

json vec_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json level_json(const MeshLevel& m) {
  return {{"name", m.name},
          {"background_cell_m", m.background_cell_m},
          {"domain_min_cfd_m", vec_json(m.domain_min)},
          {"domain_max_cfd_m", vec_json(m.domain_max)},
          {"wing_levels", {m.wing_level_min, m.wing_level_max}},
          {"tip_plate_levels", {m.plate_level_min, m.plate_level_max}},
          {"fuselage_levels", {m.body_level_min, m.body_level_max}},
          {"feature_level", m.feature_level},
          {"near_box_level", m.near_level},
          {"gap_box_level", m.gap_level},
          {"wake_box_level", m.wake_level},
          {"layers", m.layers},
          {"surface_mesh_size_m", {m.surface_size_min_m, m.surface_size_max_m}},
          {"surface_points_per_side", m.surface_points_per_side},
          {"finest_cell_m", m.background_cell_m / std::pow(2.0, std::max({m.wing_level_max, m.plate_level_max,
                                                                          m.feature_level}))}};
}

json check_mesh_summary(const fs::path& log) {
  const std::string text = slurp(log);
  json j;
  std::smatch m;
  auto grab = [&](const std::string& re, const std::string& key) {
    if (std::regex_search(text, m, std::regex(re))) j[key] = std::stod(m[1]);
  };
  grab(R"(\n\s*cells:\s+(\d+))", "cells");
  grab(R"(\n\s*faces:\s+(\d+))", "faces");
  grab(R"(\n\s*points:\s+(\d+))", "points");
  grab(R"(non-orthogonality Max: ([0-9.eE+-]+))", "max_non_orthogonality_deg");
  grab(R"(Max skewness = ([0-9.eE+-]+))", "max_skewness");
  grab(R"(Max aspect ratio = ([0-9.eE+-]+))", "max_aspect_ratio");
  if (std::regex_search(text, m, std::regex(R"(Failed (\d+) mesh checks)"))) {
    j["failed_checks"] = std::stoi(m[1]);
    j["verdict"] = m[0].str();
  } else if (text.find("Mesh OK.") != std::string::npos) {
    j["failed_checks"] = 0;
    j["verdict"] = "Mesh OK.";
  }
  std::string notes;
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line))
    if (line.find("***") != std::string::npos) notes += line.substr(line.find("***")) + "\n";
  j["warnings"] = notes;
  return j;
}

std::string openfoam_version(const fs::path& log) {
  std::smatch m;
  const std::string text = slurp(log);
  if (std::regex_search(text, m, std::regex(R"(Build\s*:\s*([^\n]+))"))) return "v1912 (" + m[1].str() + ")";
  return "v1912";
}

struct Common {
  std::string geometry = "config/vehicles/kp2-geometry.yaml";
  std::string level = "medium";
  std::string mesh_dir;
  int ranks = 2;
  double mesh_timeout_s = 3600;
  std::string self;
  fs::path mesh_path() const { return mesh_dir.empty() ? runs_root() / ("mesh-" + level) : fs::path(mesh_dir); }
};

// Builds the mesh once for a level; returns mesh.json.
json ensure_mesh(const Common& c, bool force) {
  const fs::path dir = fs::absolute(c.mesh_path());
  if (!force && fs::exists(dir / "mesh.json")) return json::parse(slurp(dir / "mesh.json"));
  const auto t0 = std::chrono::steady_clock::now();
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto g = vdt::geometry::Geometry::load_file(c.geometry);
  log_line("mesh " + c.level + ": gmsh surface");
  const MeshLevel lvl = mesh_level(c.level);
  SurfaceOptions so;
  so.points_per_side = lvl.surface_points_per_side;
  so.mesh_size_min_m = lvl.surface_size_min_m;
  so.mesh_size_max_m = lvl.surface_size_max_m;
  const Surface surf = build_surface(g, so);
  write_stl(surf, dir / "kp2.stl");
  write_mesh_case(dir, dir / "kp2.stl", lvl, surf.check.bbox_min, surf.check.bbox_max, c.ranks);
  json steps = json::array();
  auto step = [&](const std::string& name, const std::vector<std::string>& argv) {
    log_line("mesh " + c.level + ": " + name);
    const StepResult r = run_step(dir, name, argv, c.mesh_timeout_s);
    steps.push_back({{"step", name}, {"command", r.command_line()}, {"exit_code", r.exit_code}, {"wall_s", r.wall_s}});
    if (!r.ok())
      throw std::runtime_error(name + " failed (exit " + std::to_string(r.exit_code) + (r.timed_out ? ", timed out" : "") +
                               "), see " + r.log.string() + ":\n" + tail(r.log, 15));
  };
  step("surfaceCheck", {"surfaceCheck", "constant/triSurface/kp2.stl"});
  step("blockMesh", {"blockMesh"});
  step("surfaceFeatureExtract", {"surfaceFeatureExtract"});
  if (c.ranks > 1) {
    step("decomposePar", {"decomposePar", "-force"});
    step("snappyHexMesh", parallel("snappyHexMesh", c.ranks, {"-overwrite"}));
    step("reconstructParMesh", {"reconstructParMesh", "-constant", "-mergeTol", "1e-6"});
  } else {
    step("snappyHexMesh", {"snappyHexMesh", "-overwrite"});
  }
  step("checkMesh", {"checkMesh", "-constant"});
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("processor", 0) == 0) fs::remove_all(e.path());
  const std::string surface_check = slurp(dir / "log.surfaceCheck");
  json j{{"format", "vdt-cfd-mesh"},
         {"level", level_json(lvl)},
         {"dir", dir.string()},
         {"geometry", {{"file", c.geometry}, {"sha256", g.sha256()}}},
         {"surface",
          {{"generator", "gmsh " + surf.gmsh_version + " OCC: ruled ThruSections lofts + revolved fuselage, fused"},
           {"triangles", surf.check.triangles},
           {"closed", surf.check.closed()},
           {"surfaceCheck_closed", surface_check.find("Surface is closed") != std::string::npos},
           {"area_m2", surf.check.area_m2},
           {"volume_m3", surf.check.enclosed_volume_m3},
           {"regions", json::array()}}},
         {"checkMesh", check_mesh_summary(dir / "log.checkMesh")},
         {"steps", steps},
         {"ranks", c.ranks},
         {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()},
         {"openfoam_version", openfoam_version(dir / "log.blockMesh")},
         {"command", c.self + " mesh --geometry " + c.geometry + " --level " + c.level + " --mesh " + dir.string()},
         {"created_utc", now_utc()}};
  for (const auto& r : surf.regions) j["surface"]["regions"].push_back({{"name", r.name}, {"triangles", r.triangles.size()}});
  write_atomic(dir / "mesh.json", j.dump(2) + "\n");
  log_line("mesh " + c.level + ": " + std::to_string(j["checkMesh"].value("cells", 0.0)) + " cells in " +
           std::to_string(j["wall_s"].get<double>()) + " s");
  return j;
}

std::string case_id_for(const std::string& level, double a, double b, double v) {
  std::ostringstream os;
  os << "kp2-" << level << "-a" << std::showpos << std::fixed << std::setprecision(2) << a << "-b" << b << "-v"
     << std::noshowpos << std::setprecision(1) << v;
  return os.str();
}

struct CaseArgs {
  double alpha = 0, beta = 0, speed = 25;
  int iterations = 0, window = 0;
  std::string case_id, out, runs_dir = (runs_root() / "cases").string();
  double timeout_s = 2400;
  bool keep = false;
};

std::map<std::string, double> final_residuals(const fs::path& log, int& iterations_run, double& continuity) {
  std::map<std::string, double> res;
  std::ifstream is(log);
  std::string line;
  const std::regex re(R"(Solving for (\w+), Initial residual = ([-+0-9.eEnaif]+))");
  const std::regex time_re(R"(^Time = (\d+))");
  const std::regex cont_re(R"(continuity errors : sum local = ([-+0-9.eE]+))");
  std::smatch m;
  iterations_run = 0;
  while (std::getline(is, line)) {
    if (std::regex_search(line, m, time_re)) iterations_run = std::stoi(m[1]);
    else if (std::regex_search(line, m, re)) res[m[1]] = std::strtod(m[2].str().c_str(), nullptr);
    else if (std::regex_search(line, m, cont_re)) continuity = std::stod(m[1]);
  }
  return res;
}

json run_case(const Common& c, CaseArgs a) {
  const json mesh = ensure_mesh(c, false);
  const MeshLevel lvl = mesh_level(c.level);
  if (a.iterations <= 0) a.iterations = lvl.iterations;
  if (a.window <= 0) a.window = lvl.average_window;
  if (a.case_id.empty()) a.case_id = case_id_for(c.level, a.alpha, a.beta, a.speed);
  const auto g = vdt::geometry::Geometry::load_file(c.geometry);
  if (g.sha256() != mesh["geometry"]["sha256"].get<std::string>())
    throw std::runtime_error("the mesh in " + mesh["dir"].get<std::string>() + " was made from another geometry (sha256 " +
                             mesh["geometry"]["sha256"].get<std::string>() + "); rebuild it with `mesh --force`");
  const ReferenceValues ref = reference_values(g);
  const fs::path dir = fs::absolute(fs::path(a.runs_dir) / a.case_id);
  const auto t0 = std::chrono::steady_clock::now();
  json attempts = json::array();
  StepResult solve;
  FlowCase f{a.case_id, a.alpha, a.beta, a.speed, a.iterations, a.window, false, c.ranks};
  std::string retry_reason;
  CoefficientFile coeffs;
  std::vector<AeroCoefficients> history;
  const double ar = a.alpha * M_PI / 180.0, br = a.beta * M_PI / 180.0;
  for (int attempt = 0; attempt < 2; ++attempt) {
    f.conservative = attempt > 0;
    fs::remove_all(dir);
    fs::create_directories(dir / "constant");
    fs::copy(fs::path(mesh["dir"].get<std::string>()) / "constant" / "polyMesh", dir / "constant" / "polyMesh",
             fs::copy_options::recursive);
    write_flow_case(dir, f, ref);
    log_line("case " + a.case_id + (f.conservative ? " (retry, conservative)" : "") + ": decomposePar");
    StepResult dec = run_step(dir, "decomposePar", {"decomposePar", "-force"}, 600);
    json att{{"attempt", attempt + 1}, {"conservative", f.conservative}, {"decomposePar_exit", dec.exit_code}};
    if (!dec.ok()) {
      att["failure"] = "decomposePar failed";
      attempts.push_back(att);
      throw std::runtime_error("decomposePar failed: " + tail(dec.log, 15));
    }
    log_line("case " + a.case_id + ": simpleFoam, " + std::to_string(a.iterations) + " iterations");
    solve = run_step(dir, "simpleFoam", parallel("simpleFoam", c.ranks), a.timeout_s);
    att["simpleFoam_exit"] = solve.exit_code;
    att["timed_out"] = solve.timed_out;
    att["wall_s"] = solve.wall_s;
    const fs::path cf = dir / "postProcessing" / "forceCoeffs1" / "0" / "coefficient.dat";
    history.clear();
    bool finite = false;
    if (fs::exists(cf)) {
      coeffs = read_coefficient_file(cf);
      for (const auto& r : coeffs.rows) history.push_back(to_aerodb(coeffs, r, ar, br, ref));
      finite = !history.empty() && std::isfinite(history.back().CL) && std::isfinite(history.back().CD);
    }
    const std::string text = slurp(solve.log);
    // Every log opens with "Floating point exception trapping enabled": only a trap's stack trace is a divergence.
    const bool fpe = !solve.timed_out && (solve.exit_code == 136 || text.find("sigFpe::sigHandler") != std::string::npos);
    if (solve.ok() && finite) {
      attempts.push_back(att);
      break;
    }
    std::string why = solve.timed_out ? "wall-clock limit of " + std::to_string(static_cast<int>(a.timeout_s)) + " s reached"
                      : fpe           ? "divergence (SIGFPE, exit " + std::to_string(solve.exit_code) + ")"
                          : !finite ? "non-finite coefficients (exit " + std::to_string(solve.exit_code) + ")"
                                    : "simpleFoam exit " + std::to_string(solve.exit_code) + (solve.timed_out ? " (wall-clock limit)" : "");
    att["failure"] = why;
    attempts.push_back(att);
    log_line("case " + a.case_id + ": " + why);
    if (attempt == 0) retry_reason = why;
    if (solve.timed_out && history.size() > 0) break;  // a time-out is not retried: report what there is
    if (attempt == 1) {
      // Both attempts failed: write a failed result (flagged, never hidden).
    }
  }
  const Convergence conv = judge(history, a.window);
  int iterations_run = 0;
  double continuity = NAN;
  const auto residuals = final_residuals(solve.log, iterations_run, continuity);
  const bool success = solve.ok() && !history.empty() && std::isfinite(history.back().CL);
  auto mean = [&](const char* k) { return conv.coefficients.count(k) ? conv.coefficients.at(k).mean : NAN; };
  json stats_j = json::object();
  for (const auto& [k, s] : conv.coefficients)
    stats_j[k] = {{"mean", s.mean}, {"std", s.std}, {"min", s.min}, {"max", s.max}, {"max_minus_min", s.spread()},
                  {"last", s.last}, {"drift_half_windows", s.drift}};
  // Per-region AeroDB coefficients (means over the same window).
  json regions = json::object();
  for (const auto& r : surface_regions()) {
    const fs::path rf = dir / "postProcessing" / ("forceCoeffs_" + r) / "0" / "coefficient.dat";
    if (!fs::exists(rf)) continue;
    const CoefficientFile rc = read_coefficient_file(rf);
    std::vector<AeroCoefficients> h;
    for (const auto& row : rc.rows) h.push_back(to_aerodb(rc, row, ar, br, ref));
    const Convergence cr = judge(h, a.window);
    json o;
    for (const char* k : {"CL", "CD", "CY", "Cl", "Cm", "Cn"}) o[k] = cr.coefficients.count(k) ? cr.coefficients.at(k).mean : NAN;
    regions[r] = o;
  }
  json tail_rows = json::array();
  const std::size_t ntail = std::min<std::size_t>(50, coeffs.rows.size());
  for (std::size_t i = coeffs.rows.size() - ntail; i < coeffs.rows.size(); ++i) {
    const auto& r = coeffs.rows[i];
    const AeroCoefficients ac = to_aerodb(coeffs, r, ar, br, ref);
    tail_rows.push_back({r[0], r[1], r[2], r[3], r[4], r[5], r[6], ac.CL, ac.CD, ac.CY, ac.Cl, ac.Cm, ac.Cn});
  }
  const double total_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double V = a.speed;
  std::ostringstream cmd;
  cmd << c.self << " case --geometry " << c.geometry << " --level " << c.level << " --mesh "
      << mesh["dir"].get<std::string>() << " --alpha " << a.alpha << " --beta " << a.beta << " --speed " << a.speed
      << " --iterations " << a.iterations << " --window " << a.window << " --case-id " << a.case_id
      << (a.out.empty() ? "" : " --out " + a.out);
  json j{
      {"format", "vdt-cfd-case"},
      {"format_version", 1},
      {"case_id", a.case_id},
      {"source", "OpenFOAM v1912 simpleFoam k-omega SST (RANS, steady, incompressible)"},
      {"status", !success ? "failed" : conv.settled ? "converged" : "not_settled"},
      {"alpha_deg", a.alpha},
      {"beta_deg", a.beta},
      {"alpha_rad", ar},
      {"beta_rad", br},
      {"speed_mps", V},
      {"mach", V / 340.3},
      {"reynolds_per_chord", V * ref.chord_m / FlowConstants{}.nu_m2_s},
      {"coefficients",
       {{"CL", mean("CL")}, {"CD", mean("CD")}, {"CY", mean("CY")}, {"Cl", mean("Cl")}, {"Cm", mean("Cm")}, {"Cn", mean("Cn")}}},
      {"body_axes", {{"CX", mean("CX")}, {"CY", mean("CYb")}, {"CZ", mean("CZ")}}},
      {"coefficients_by_region", regions},
      {"axes",
       "AeroDB (docs/AERODB.md): CD, CY, CL in wind axes (CD along -x_wind, CY along +y_wind, CL along -z_wind); Cl, Cm, "
       "Cn in body FRD about the moment reference point, Cl and Cn on b, Cm on c. body_axes: CX, CY, CZ body FRD on S. "
       "Values are means over the convergence window."},
      {"reference",
       {{"area_m2", ref.area_m2},
        {"span_m", ref.span_m},
        {"chord_m", ref.chord_m},
        {"moment_reference_point_body_m", vec_json(g.reference().moment_reference_point_m)},
        {"forceCoeffs",
         "CFD frame = body FRD rotated 180 deg about y (x_cfd=-x_b, y_cfd=y_b, z_cfd=-z_b); forceCoeffs dragDir (1 0 0), "
         "liftDir (0 0 1), pitchAxis (0 1 0), CofR = ARP, Aref = S, lRef = c for all three moments (roll and yaw "
         "rescaled by c/b here)"}}},
      {"convergence",
       {{"window_iterations", conv.window}, {"settled", conv.settled}, {"reasons", conv.reasons}, {"stats", stats_j}}},
      {"geometry", {{"file", c.geometry}, {"sha256", g.sha256()}}},
      {"mesh",
       {{"level", mesh["level"]},
        {"cells", mesh["checkMesh"].value("cells", 0.0)},
        {"checkMesh", mesh["checkMesh"]},
        {"surface_triangles", mesh["surface"]["triangles"]},
        {"mesh_wall_s", mesh["wall_s"]},
        {"command", mesh["command"]}}},
      {"solver",
       {{"settings", solver_settings_summary(f)},
        {"ranks", c.ranks},
        {"iterations_requested", a.iterations},
        {"iterations_run", iterations_run},
        {"retried", attempts.size() > 1},
        {"retry_reason", retry_reason},
        {"attempts", attempts},
        {"final_initial_residuals", residuals},
        {"final_continuity_sum_local", continuity},
        {"inflow", {{"turbulence_intensity", FlowConstants{}.turbulence_intensity},
                    {"viscosity_ratio", FlowConstants{}.viscosity_ratio},
                    {"nu_m2_s", FlowConstants{}.nu_m2_s},
                    {"rho_kg_m3", FlowConstants{}.rho_kg_m3}}},
        {"freestream_cfd_mps", vec_json(freestream_cfd(ar, br, V))}}},
      {"history_tail",
       {{"columns", {"Time", "Cd", "Cs", "Cl", "CmRoll", "CmPitch", "CmYaw", "CL", "CD", "CY", "Cl_aerodb", "Cm", "Cn"}},
        {"note", "Time..CmYaw: forceCoeffs1 coefficient.dat as written (CFD body axes, lRef = c); then AeroDB"},
        {"rows", tail_rows}}},
      {"wall_time_s", total_wall},
      {"openfoam_version", openfoam_version(solve.log)},
      {"command", cmd.str()},
      {"run_dir", portable(fs::absolute(dir))},
      {"created_utc", now_utc()}};
  if (!a.out.empty()) {
    write_atomic(a.out, j.dump(2) + "\n");
    // The raw forceCoeffs file (header and last 50 rows) and the solver log's tail, next to the result.
    const fs::path cf = dir / "postProcessing" / "forceCoeffs1" / "0" / "coefficient.dat";
    if (fs::exists(cf)) {
      std::ifstream is(cf);
      std::string line, head;
      std::vector<std::string> rows;
      while (std::getline(is, line)) (line.rfind("#", 0) == 0 ? head += line + "\n" : (rows.push_back(line), head));
      std::string t = head;
      // as many rows as the convergence window (at least 50), so an importer can average the same iterations
      const std::size_t keep = std::max<std::size_t>(50, static_cast<std::size_t>(a.window));
      for (std::size_t i = rows.size() > keep ? rows.size() - keep : 0; i < rows.size(); ++i) t += rows[i] + "\n";
      write_atomic(fs::path(a.out).replace_extension(".coefficient.dat"), t);
    }
    write_atomic(fs::path(a.out).replace_extension(".simpleFoam.log.tail"), tail(solve.log, 60));
  }
  log_line("case " + a.case_id + ": " + j["status"].get<std::string>() + " CL " + std::to_string(mean("CL")) + " CD " +
           std::to_string(mean("CD")) + " Cm " + std::to_string(mean("Cm")) + " in " + std::to_string(total_wall) + " s");
  if (!a.keep) {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().rfind("processor", 0) == 0) fs::remove_all(e.path());
    fs::remove_all(dir / "constant" / "polyMesh");
  }
  return j;
}

// Maximin Latin hypercube on [0,1]^2 with a fixed seed (best of `candidates` random LHS designs).
std::vector<std::array<double, 2>> maximin_lhs(int n, unsigned seed, int candidates) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::array<double, 2>> best;
  double best_d = -1;
  for (int k = 0; k < candidates; ++k) {
    std::vector<int> p0(static_cast<std::size_t>(n)), p1(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) p0[static_cast<std::size_t>(i)] = p1[static_cast<std::size_t>(i)] = i;
    std::shuffle(p0.begin(), p0.end(), rng);
    std::shuffle(p1.begin(), p1.end(), rng);
    std::vector<std::array<double, 2>> d;
    for (int i = 0; i < n; ++i)
      d.push_back({(p0[static_cast<std::size_t>(i)] + u(rng)) / n, (p1[static_cast<std::size_t>(i)] + u(rng)) / n});
    double md = 1e9;
    for (std::size_t i = 0; i < d.size(); ++i)
      for (std::size_t j = i + 1; j < d.size(); ++j)
        md = std::min(md, std::hypot(d[i][0] - d[j][0], d[i][1] - d[j][1]));
    if (md > best_d) {
      best_d = md;
      best = d;
    }
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kp2-cfd: the KP-2's OpenFOAM v1912 source (docs/CFD.md)"};
  app.require_subcommand(1);
  Common c;
  c.self = portable(fs::absolute(fs::path(argv[0])));
  auto add_common = [&](CLI::App* s) {
    s->add_option("--geometry", c.geometry, "vdt-geometry file")->capture_default_str();
    s->add_option("--level", c.level, "mesh level: smoke, coarse, medium, fine")->capture_default_str();
    s->add_option("--mesh", c.mesh_dir, "mesh directory (default $VDT_CFD_RUNS/mesh-<level>, VDT_CFD_RUNS defaulting to runs/cfd)");
    s->add_option("--ranks", c.ranks, "MPI ranks")->capture_default_str();
  };
  std::string stl_out = "kp2.stl";
  SurfaceOptions so;
  auto* s_surface = app.add_subcommand("surface", "gmsh surface -> multi-solid STL in the CFD frame");
  s_surface->add_option("--geometry", c.geometry);
  s_surface->add_option("--out", stl_out);
  s_surface->add_option("--points", so.points_per_side);
  s_surface->add_option("--hmin", so.mesh_size_min_m);
  s_surface->add_option("--hmax", so.mesh_size_max_m);
  s_surface->add_option("--p2pi", so.points_per_2pi);
  bool force = false;
  auto* s_mesh = app.add_subcommand("mesh", "build the mesh of a level once");
  add_common(s_mesh);
  s_mesh->add_flag("--force", force, "rebuild even if mesh.json exists");
  CaseArgs ca;
  auto* s_case = app.add_subcommand("case", "run one flow case");
  add_common(s_case);
  s_case->add_option("--alpha", ca.alpha, "deg")->required();
  s_case->add_option("--beta", ca.beta, "deg")->required();
  s_case->add_option("--speed", ca.speed, "m/s")->capture_default_str();
  s_case->add_option("--iterations", ca.iterations, "simpleFoam iterations (default: the level's)");
  s_case->add_option("--window", ca.window, "convergence window (default: the level's)");
  s_case->add_option("--case-id", ca.case_id);
  s_case->add_option("--out", ca.out, "result JSON (written atomically)");
  s_case->add_option("--runs-dir", ca.runs_dir)->capture_default_str();
  s_case->add_option("--timeout", ca.timeout_s, "simpleFoam wall-clock limit, s")->capture_default_str();
  s_case->add_flag("--keep", ca.keep, "keep the decomposed case");
  int n_lhs = 12;
  unsigned seed = 20240612;
  std::string out_dir = "data/aero/cfd/cases", plan_file = "data/aero/cfd/campaign_plan.json";
  auto* s_camp = app.add_subcommand("campaign", "the resumable campaign: beta-0 anchors then a maximin LHS");
  add_common(s_camp);
  s_camp->add_option("--lhs", n_lhs, "number of LHS points")->capture_default_str();
  s_camp->add_option("--seed", seed)->capture_default_str();
  s_camp->add_option("--out-dir", out_dir)->capture_default_str();
  s_camp->add_option("--plan", plan_file)->capture_default_str();
  s_camp->add_option("--iterations", ca.iterations);
  s_camp->add_option("--window", ca.window);
  s_camp->add_option("--speed", ca.speed)->capture_default_str();
  s_camp->add_option("--runs-dir", ca.runs_dir)->capture_default_str();
  s_camp->add_option("--timeout", ca.timeout_s)->capture_default_str();
  int limit = 1000000;
  s_camp->add_option("--limit", limit, "run at most this many new cases, then stop")->capture_default_str();
  std::vector<std::string> study_files;
  std::string study_out = "data/aero/cfd/mesh_study.json";
  auto* s_study = app.add_subcommand("study", "mesh-study summary from case result files");
  s_study->add_option("files", study_files)->required();
  s_study->add_option("--out", study_out)->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    if (*s_surface) {
      const auto g = vdt::geometry::Geometry::load_file(c.geometry);
      const Surface surf = build_surface(g, so);
      write_stl(surf, stl_out);
      std::cout << stl_out << ": " << surf.check.triangles << " triangles, closed " << surf.check.closed() << ", area "
                << surf.check.area_m2 << " m2, volume " << surf.check.enclosed_volume_m3 << " m3\n";
      for (const auto& r : surf.regions) std::cout << "  " << r.name << ": " << r.triangles.size() << " triangles\n";
    } else if (*s_mesh) {
      std::cout << ensure_mesh(c, force).dump(2) << "\n";
    } else if (*s_case) {
      const json j = run_case(c, ca);
      return j["status"] == "failed" ? 2 : 0;
    } else if (*s_camp) {
      // The plan: beta-0 anchors first (they double as the mesh-study points), then the LHS over the box.
      std::vector<std::array<double, 2>> plan{{0.0, 0.0}, {10.0, 0.0}, {-10.0, 0.0}, {20.0, 0.0}};
      for (const auto& p : maximin_lhs(n_lhs, seed, 4000))
        plan.push_back({std::round((-20.0 + 50.0 * p[0]) * 100.0) / 100.0, std::round((20.0 * p[1]) * 100.0) / 100.0});
      json pj{{"format", "vdt-cfd-campaign-plan"},
              {"level", c.level},
              {"speed_mps", ca.speed},
              {"seed", seed},
              {"design", "4 beta-0 anchors (alpha 0, 10, -10, 20) then a maximin Latin hypercube of " +
                             std::to_string(n_lhs) + " points (best of 4000, mt19937) on alpha [-20, 30] x beta [0, 20] deg"},
              {"cases", json::array()}};
      for (const auto& p : plan)
        pj["cases"].push_back({{"case_id", case_id_for(c.level, p[0], p[1], ca.speed)}, {"alpha_deg", p[0]}, {"beta_deg", p[1]}});
      write_atomic(plan_file, pj.dump(2) + "\n");
      ensure_mesh(c, false);
      int done = 0, ran = 0;
      for (const auto& p : pj["cases"]) {
        const std::string id = p["case_id"];
        const fs::path out = fs::path(out_dir) / (id + ".json");
        if (fs::exists(out)) {
          ++done;
          log_line("campaign: " + id + " already done, skipped");
          continue;
        }
        if (ran >= limit) break;
        CaseArgs a = ca;
        a.alpha = p["alpha_deg"];
        a.beta = p["beta_deg"];
        a.case_id = id;
        a.out = out.string();
        try {
          run_case(c, a);
        } catch (const std::exception& e) {
          log_line("campaign: " + id + " failed: " + e.what());
        }
        ++ran;
        log_line("campaign: " + std::to_string(done + ran) + "/" + std::to_string(pj["cases"].size()) + " cases");
      }
    } else if (*s_study) {
      json rows = json::array();
      for (const auto& f : study_files) {
        if (!fs::exists(f)) continue;  // a point not yet run
        const json j = json::parse(slurp(f));
        rows.push_back({{"case_id", j["case_id"]},
                        {"level", j["mesh"]["level"]["name"]},
                        {"cells", j["mesh"]["cells"]},
                        {"alpha_deg", j["alpha_deg"]},
                        {"beta_deg", j["beta_deg"]},
                        {"iterations", j["solver"]["iterations_run"]},
                        {"mesh_wall_s", j["mesh"]["mesh_wall_s"]},
                        {"case_wall_s", j["wall_time_s"]},
                        {"status", j["status"]},
                        {"coefficients", j["coefficients"]},
                        {"spread_max_minus_min",
                         {{"CL", j["convergence"]["stats"]["CL"]["max_minus_min"]},
                          {"CD", j["convergence"]["stats"]["CD"]["max_minus_min"]},
                          {"Cm", j["convergence"]["stats"]["Cm"]["max_minus_min"]}}},
                        {"file", f}});
      }
      // The meshes themselves (cells, checkMesh, cost), from every <runs root>/mesh-<level>/mesh.json.
      json meshes = json::array();
      for (const auto& level : mesh_level_names()) {
        const fs::path mj = runs_root() / ("mesh-" + level) / "mesh.json";
        if (!fs::exists(mj)) continue;
        const json m = json::parse(slurp(mj));
        meshes.push_back({{"level", m["level"]}, {"cells", m["checkMesh"].value("cells", 0.0)},
                          {"checkMesh", m["checkMesh"]}, {"steps", m["steps"]}, {"wall_s", m["wall_s"]},
                          {"surface_triangles", m["surface"]["triangles"]}});
      }
      json out{{"format", "vdt-cfd-mesh-study"}, {"created_utc", now_utc()}, {"meshes", meshes}, {"rows", rows}};
      write_atomic(study_out, out.dump(2) + "\n");
      std::cout << out.dump(2) << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "kp2-cfd: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
