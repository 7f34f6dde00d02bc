// The XFOIL driver against the real Debian xfoil 6.99 under xvfb-run (no mock): lift slope and zero-lift angle
// of NACA 0012 and 4412 at Re 4e5, unconverged points reported, timeouts, missing programs.
#include <gtest/gtest.h>

#include <dirent.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "vdt/airfoil/errors.hpp"
#include "vdt/airfoil/polar.hpp"
#include "vdt/airfoil/xfoil_driver.hpp"

namespace va = vdt::airfoil;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

namespace {

va::SweepSpec spec_4e5(double max_deg) {
  va::SweepSpec s;
  s.reynolds = 4e5;
  s.mach = 0.0;
  s.ncrit = 9.0;
  s.iterations = 100;
  s.alpha_max_deg = max_deg;
  s.alpha_min_deg = -max_deg;
  s.alpha_step_deg = 1.0;
  return s;
}

va::Polar to_polar(const va::SweepResult& r) {
  std::vector<va::PolarPoint> pts;
  for (const auto& row : r.rows) pts.push_back({row.alpha_deg * kDeg, row.cl, row.cd, row.cm, va::PointOrigin::kXfoil});
  return va::Polar(r.spec.reynolds, r.spec.mach, pts);
}

// Every requested angle is in exactly one of converged / failed / rejected.
void expect_partition(const va::SweepResult& r) {
  std::multiset<double> all(r.converged_deg.begin(), r.converged_deg.end());
  for (const auto& f : r.failed) {
    all.insert(f.alpha_deg);
    EXPECT_FALSE(f.reason.empty());
  }
  for (const auto& f : r.rejected) {
    all.insert(f.alpha_deg);
    EXPECT_FALSE(f.reason.empty());
  }
  EXPECT_EQ(all, std::multiset<double>(r.requested_deg.begin(), r.requested_deg.end()));
  EXPECT_EQ(r.rows.size(), r.converged_deg.size());
}

// Live (not zombie) processes whose process group is `pgid`, from /proc.
int live_processes_in_group(int pgid) {
  int n = 0;
  DIR* d = opendir("/proc");
  if (d == nullptr) return -1;
  while (dirent* e = readdir(d)) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    std::ifstream in(std::string("/proc/") + e->d_name + "/stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    char state = '?';
    int ppid = 0, pgrp = 0;
    rest >> state >> ppid >> pgrp;
    if (pgrp == pgid && state != 'Z' && state != 'X') ++n;
  }
  closedir(d);
  return n;
}

// X server lock files (/tmp/.X<n>-lock) whose server process is gone: what a SIGKILLed Xvfb leaves behind.
std::set<std::string> stale_x_locks() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/tmp", ec)) {
    const auto name = e.path().filename().string();
    if (name.rfind(".X", 0) != 0 || name.size() < 7 || name.substr(name.size() - 5) != "-lock") continue;
    std::ifstream in(e.path());
    long pid = 0;
    in >> pid;
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) out.insert(name);
  }
  return out;
}

}  // namespace

// Thin-airfoil theory gives dCL/dalpha = 2 pi per rad. Thickness raises the inviscid slope by about 0.77 t/c
// (+9 % at 12 %); the boundary layer's decambering lowers it by 5-15 % (wind-tunnel slopes of 12 % sections are
// 5.7-6.3 /rad); at Re 4e5 XFOIL's transition point moves forward with alpha, which bends CL(alpha) of the
// 0012 upwards between 0 and 4 deg by a few per cent. Band: 0.85 to 1.15 times 2 pi, fitted over -4..4 deg.
TEST(XfoilDriver, Naca0012LiftSlopeNearTwoPiAndZeroLiftAtZeroAlpha) {
  const auto r = va::run_sweep(va::AirfoilSpec::naca4("0012"), spec_4e5(6));
  expect_partition(r);
  EXPECT_EQ(r.xfoil_version, "6.99");
  EXPECT_TRUE(r.init_confirmed) << r.log_tail;
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.exit_status, "exit code 0");
  EXPECT_TRUE(r.failed.empty()) << r.failed.front().alpha_deg << " " << r.failed.front().reason;
  const auto polar = to_polar(r);
  EXPECT_NEAR(polar.at(0.0).cl, 0.0, 1e-3);  // symmetry
  for (double a = 1; a <= 6; a += 1) EXPECT_NEAR(polar.at(a * kDeg).cl, -polar.at(-a * kDeg).cl, 2e-3) << a;
  const auto fit = polar.lift_fit(-4.01 * kDeg, 4.01 * kDeg);
  EXPECT_GT(fit.slope, 0.85 * 2 * kPi);
  EXPECT_LT(fit.slope, 1.15 * 2 * kPi);
  EXPECT_NEAR(polar.at(0.0).cd, 0.0085, 0.004);  // laminar-turbulent CD0 at Re 4e5 (measured sections: 0.006-0.01)
}

// Thin-airfoil theory puts alpha_L0 of the NACA 4412 at -4.15 deg; Abbott & von Doenhoff measure about -4.0 deg at
// high Re; viscous decambering at Re 4e5 shifts it by a few tenths. Band: -4 +- 0.75 deg.
TEST(XfoilDriver, Naca4412ZeroLiftAngleNearMinusFourDegrees) {
  const auto r = va::run_sweep(va::AirfoilSpec::naca4("NACA 4412"), spec_4e5(6));
  expect_partition(r);
  EXPECT_TRUE(r.init_confirmed);
  const auto polar = to_polar(r);
  const auto fit = polar.lift_fit(-4.01 * kDeg, 4.01 * kDeg);
  EXPECT_NEAR(fit.alpha_zero_lift / kDeg, -4.0, 0.75);
  EXPECT_GT(fit.slope, 0.85 * 2 * kPi);
  EXPECT_LT(fit.slope, 1.15 * 2 * kPi);
  EXPECT_LT(polar.at(0.0).cm, -0.08);  // cambered: nose-down moment about c/4 (TAT: -0.1)
}

// NACA 0012 at Re 1e5 marched to +-25 deg with ITER 30: XFOIL fails on some angles (measured: 8, 13, 14 deg)
// and writes invalid rows (CDp > CD) past 20 deg. None may disappear silently.
TEST(XfoilDriver, UnconvergedAndInvalidPointsAreReported) {
  va::SweepSpec s;
  s.reynolds = 1e5;
  s.iterations = 30;
  s.alpha_max_deg = 25;
  s.alpha_min_deg = -25;
  s.alpha_step_deg = 1;
  const auto r = va::run_sweep(va::AirfoilSpec::naca4("0012"), s);
  expect_partition(r);
  EXPECT_EQ(r.requested_deg.size(), 51u);
  EXPECT_FALSE(r.failed.empty());
  EXPECT_FALSE(r.rejected.empty());
  for (const auto& f : r.failed) EXPECT_NE(f.reason.find("converge"), std::string::npos) << f.alpha_deg << ": " << f.reason;
  for (const auto& f : r.rejected) EXPECT_NE(f.reason.find("CDp"), std::string::npos) << f.reason;
  for (const auto& row : r.rows) EXPECT_LE(row.cdp, row.cd);
  EXPECT_FALSE(r.log_tail.empty());
}

// A script that leaves xfoil waiting for a mouse click (GDES ADDP) hangs for ever under Xvfb: the timeout must
// kill xvfb-run, its Xvfb and xfoil.
TEST(XfoilDriver, TimeoutKillsAHungRunAndItsXvfb) {
  va::XfoilOptions o;
  o.timeout = std::chrono::milliseconds(1500);
  const auto stale_before = stale_x_locks();
  const auto t0 = std::chrono::steady_clock::now();
  const auto run = va::run_xfoil_script("NACA 0012\nGDES\nADDP\n", o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(run.outcome.timed_out);
  EXPECT_LT(wall, 4.0);
  EXPECT_GT(run.outcome.pid, 0);
  EXPECT_EQ(live_processes_in_group(run.outcome.pid), 0);
  EXPECT_FALSE(std::filesystem::exists(run.work_directory));
  for (const auto& lock : stale_x_locks()) EXPECT_TRUE(stale_before.count(lock)) << "stale X lock left: /tmp/" << lock;
}

TEST(XfoilDriver, TimeoutMidSweepKeepsPointsAndReportsTheRest) {
  va::SweepSpec s = spec_4e5(20);
  s.alpha_step_deg = 0.1;  // about 400 points, many seconds even on a fast machine
  va::XfoilOptions o;
  o.timeout = std::chrono::milliseconds(1000);
  const auto r = va::run_sweep(va::AirfoilSpec::naca4("4412"), s, o);
  EXPECT_TRUE(r.timed_out);
  expect_partition(r);
  ASSERT_FALSE(r.failed.empty());
  // The positive branch runs first, so where the cut falls decides which angles were never reached: the failed
  // list is sorted by angle, not by when XFOIL gave up, and may mix unconverged points with unreached ones.
  std::size_t unreached = 0;
  for (const auto& f : r.failed) {
    const bool not_reached = f.reason.find("not reached: the run timed out") != std::string::npos;
    const bool unconverged = f.reason.find("did not converge") != std::string::npos;
    EXPECT_TRUE(not_reached || unconverged) << f.alpha_deg << ": " << f.reason;
    if (not_reached) ++unreached;
  }
  EXPECT_GT(unreached, 0u);
}

TEST(XfoilDriver, MissingProgramsGiveAClearError) {
  va::XfoilOptions no_xfoil;
  no_xfoil.xfoil = "/nonexistent/bin/xfoil";
  try {
    va::run_sweep(va::AirfoilSpec::naca4("0012"), spec_4e5(2), no_xfoil);
    FAIL() << "no SetupError";
  } catch (const va::SetupError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("/nonexistent/bin/xfoil"), std::string::npos) << w;
    EXPECT_NE(w.find("Debian package xfoil"), std::string::npos) << w;
  }
  va::XfoilOptions no_xvfb;
  no_xvfb.xvfb_run = "vdt-test-no-such-xvfb-run";
  try {
    va::run_sweep(va::AirfoilSpec::naca4("0012"), spec_4e5(2), no_xvfb);
    FAIL() << "no SetupError";
  } catch (const va::SetupError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("'vdt-test-no-such-xvfb-run' not found on PATH"), std::string::npos) << w;
    EXPECT_NE(w.find("xvfb"), std::string::npos) << w;
  }
}

TEST(XfoilDriver, BadSpecsAreRefusedBeforeAnythingRuns) {
  va::SweepSpec s = spec_4e5(5);
  s.alpha_step_deg = 2;  // 5 is not a multiple of 2
  EXPECT_THROW(va::run_sweep(va::AirfoilSpec::naca4("0012"), s), va::InvalidInput);
  s = spec_4e5(5);
  s.reynolds = -1;
  EXPECT_THROW(va::run_sweep(va::AirfoilSpec::naca4("0012"), s), va::InvalidInput);
  EXPECT_THROW(va::AirfoilSpec::naca4("23012"), va::InvalidInput);
}

// A Selig coordinate file of the NACA 0012 (closed trailing edge, cosine spacing) gives what XFOIL's own NACA
// generator gives.
TEST(XfoilDriver, CoordinateFileMatchesBuiltInNaca) {
  const auto dir = std::filesystem::temp_directory_path() / ("vdt-airfoil-dat-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "n0012.dat";
  {
    std::ofstream out(file);
    out << "NACA 0012 from coordinates\n";
    const int n = 80;
    auto yt = [](double x) {
      return 0.6 * (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x - 0.1036 * x * x * x * x);
    };
    for (int i = n; i >= 0; --i) {
      const double x = 0.5 * (1 - std::cos(kPi * i / n));
      out << x << " " << yt(x) << "\n";
    }
    for (int i = 1; i <= n; ++i) {
      const double x = 0.5 * (1 - std::cos(kPi * i / n));
      out << x << " " << -yt(x) << "\n";
    }
  }
  va::SweepSpec s = spec_4e5(4);
  s.alpha_step_deg = 2;
  const auto from_file = va::run_sweep(va::AirfoilSpec::coordinates(file), s);
  const auto builtin = va::run_sweep(va::AirfoilSpec::naca4("0012"), s);
  expect_partition(from_file);
  ASSERT_EQ(from_file.rows.size(), builtin.rows.size());
  for (std::size_t i = 0; i < builtin.rows.size(); ++i) {
    EXPECT_NEAR(from_file.rows[i].cl, builtin.rows[i].cl, 0.02) << builtin.rows[i].alpha_deg;
    EXPECT_NEAR(from_file.rows[i].cd, builtin.rows[i].cd, 0.001) << builtin.rows[i].alpha_deg;
  }
  std::filesystem::remove_all(dir);
}

TEST(XfoilLog, InitToggleMessagesAndAttemptedAngles) {
  EXPECT_EQ(va::init_message_in_log("x\n BLs will be initialized on next point\n"), std::optional<bool>(true));
  EXPECT_EQ(va::init_message_in_log(" BLs will be initialized on next point\n BLs are assumed to be initialized\n"),
            std::optional<bool>(false));
  EXPECT_EQ(va::init_message_in_log("nothing"), std::nullopt);
  const auto a = va::attempted_alphas_in_log("       a =  8.000      CL =  0.8397\n       a = -1.500      CL = -0.1\n");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_DOUBLE_EQ(a[0], -1.5);
  EXPECT_DOUBLE_EQ(a[1], 8.0);
}

TEST(XfoilScript, MarchesOutwardWithOneInitBetweenBranches) {
  va::SweepSpec s = spec_4e5(10);
  s.alpha_step_deg = 0.5;
  s.ncrit = 7;
  const auto script = va::make_command_script(va::AirfoilSpec::naca4("4412"), s, "polar.txt", true, true);
  EXPECT_NE(script.find("NACA 4412\nPANE\nOPER\nVISC 400000\nMACH 0\nVPAR\nN 7\n\nITER 100\nPACC\npolar.txt\n\n"
                        "ASEQ 0 10 0.5\nINIT\nASEQ 0 -10 0.5\nPACC\n\nQUIT\n"),
            std::string::npos)
      << script;
  const auto req = s.requested_alphas_deg();
  EXPECT_EQ(req.size(), 42u);
  EXPECT_DOUBLE_EQ(req[21], 0.0);
  EXPECT_DOUBLE_EQ(req[22], -0.5);
}
